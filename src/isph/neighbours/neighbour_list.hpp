#pragma once
// Neighbour lists in compressed rows, built once per position update: for every real particle i (or the first
// few: a rank's own, docs/decisions.md "Particles over MPI ranks"), the
// points j (real or image, self included) with |r_ij| < support, with the kernel values and gradients
// that the sweeps reuse. The colour kernel's values are not stored: the colour function needs them only
// on the rows that meet a solid particle, where it evaluates them from the distance.
#include <cstdint>
#include <vector>

#include "isph/boundaries/points.hpp"
#include "isph/kernels/kernels.hpp"
#include "isph/neighbours/cell_grid.hpp"

namespace isph {

// What a pair keeps besides j, by dimension (docs/decisions.md, "Three dimensions"). 2D: W and
// grad_i W_ij in double, 28 bytes a pair with j. 3D, where a row is four times as long and the list would
// outweigh everything else: W and W'(r)/r in single precision, 12 bytes a pair, the gradient formed where
// it is used as (W'(r)/r) r_ij from the points' positions (Neighbourhood::grad_W). Sums over them are
// taken in double.
template <int D>
struct PairData;

template <>
struct PairData<2> {
  using Value = double;
  using Gradient = Vec<2>;  // grad_i W_ij
  // The build keeps r_ij in the pair's slot until the kernel is evaluated over the row.
  static void hold(Gradient& slot, const Vec<2>& rij) { slot = rij; }
  static Gradient store(double dW_over_r, const Gradient& held_rij) { return dW_over_r * held_rij; }
  template <class Rij>
  static Vec<2> gradient(const Gradient& g, Rij&&) { return g; }
};

template <>
struct PairData<3> {
  using Value = float;
  using Gradient = float;  // W'(r) / r
  static void hold(Gradient&, const Vec<3>&) {}
  static Gradient store(double dW_over_r, Gradient) { return static_cast<float>(dW_over_r); }
  template <class Rij>
  static Vec<3> gradient(Gradient g, Rij&& rij) { return static_cast<double>(g) * rij(); }
};

template <int D>
struct NeighbourList {
  std::vector<std::int64_t> offset;  // row i is [offset[i], offset[i+1])
  std::vector<std::int32_t> index;   // j, an index into Points
  std::vector<typename PairData<D>::Value> W;           // W(r_ij) of the main kernel
  std::vector<typename PairData<D>::Gradient> gradient;  // grad_i W_ij as PairData keeps it, 0 for the self pair

  std::size_t rows() const { return offset.empty() ? 0 : offset.size() - 1; }
  std::int64_t begin(std::size_t i) const { return offset[i]; }
  std::int64_t end(std::size_t i) const { return offset[i + 1]; }
  std::size_t pairs() const { return index.size(); }

  // Rebuild the rows of the first `rows` real points of `points` (all of them by default; a rank's own
  // particles where the others are its halo's copies); `grid` is re-binned over all points. With
  // `point_id` (a distributed run's: each point's particle id, an image's its parent's) a row's neighbours
  // come in an order that does not depend on the partition: the grid's cells in order, and in a cell by id,
  // then position (the images of one particle).
  static constexpr std::size_t all_real = static_cast<std::size_t>(-1);
  void build(const Points<D>& points, const Kernel<D>& kernel, CellGrid<D>& grid, std::size_t rows = all_real,
             const std::vector<std::int64_t>* point_id = nullptr);

 private:
  std::vector<std::int32_t> count_;
  std::vector<std::vector<double>> row_r2_;  // per thread: |r_ij|^2 of the row being filled
};

}  // namespace isph
