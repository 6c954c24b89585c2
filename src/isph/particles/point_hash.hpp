#pragma once
// Points added one at a time into square (cubic) cells of side >= a radius, the periodic axes of a domain
// wrapped, so that the points within that radius of any position lie in its 3 x 3 (x 3) block of cells (the
// layouts' spacing checks).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "isph/core/vec.hpp"
#include "isph/model/boundary.hpp"

namespace isph {

template <int D>
class PointHash {
 public:
  // Cells over [lo, hi] (points outside fall in the border cells); a periodic axis of `wrap` is wrapped (then
  // lo and hi along it are 0 and its length); Domain<D>{} wraps none.
  PointHash(Vec<D> lo, Vec<D> hi, const Domain<D>& wrap, double radius) : lo_(lo), wrap_(wrap) {
    for (int k = 0; k < D; ++k) n_[k] = std::max(1, static_cast<int>(std::floor((hi[k] - lo[k]) / radius)));
    inv_ = make_vec<D>([&](int k) { return n_[k] / (hi[k] - lo[k]); });
    std::size_t cells = 1;
    for (int k = 0; k < D; ++k) cells *= static_cast<std::size_t>(n_[k]);
    head_.assign(cells, -1);
  }

  std::size_t size() const { return points_.size(); }
  Vec<D> operator[](std::size_t k) const { return points_[k]; }
  void add(Vec<D> p) {
    const std::size_t c = cell(p);
    points_.push_back(p);
    next_.push_back(head_[c]);
    head_[c] = static_cast<std::int32_t>(points_.size() - 1);
  }
  // f(k, d) for every point k with d = p - point k, |d| < radius (radius <= the cells' side); the cells x
  // fastest, then y (then z).
  template <class F>
  void for_each_within(Vec<D> p, double radius, F&& f) const {
    std::array<std::array<int, 3>, D> along;  // the cells of the block along each axis
    std::array<int, D> count;
    for (int k = 0; k < D; ++k)
      count[k] = block(index(p[k] - lo_[k], inv_[k], n_[k]), n_[k], wrap_.periodic(k), along[k].data());
    auto visit = [&](std::size_t c) {
      for (std::int32_t k = head_[c]; k >= 0; k = next_[k]) {
        const Vec<D> d = wrap_.separation(p, points_[k]);
        if (norm2(d) < radius * radius) f(static_cast<std::size_t>(k), d);
      }
    };
    if constexpr (D == 2) {
      for (int b = 0; b < count[1]; ++b)
        for (int a = 0; a < count[0]; ++a) visit(static_cast<std::size_t>(along[1][b]) * n_[0] + along[0][a]);
    } else {
      for (int e = 0; e < count[2]; ++e)
        for (int b = 0; b < count[1]; ++b)
          for (int a = 0; a < count[0]; ++a)
            visit((static_cast<std::size_t>(along[2][e]) * n_[1] + along[1][b]) * n_[0] + along[0][a]);
    }
  }
  // Whether no point lies within `radius` of p.
  bool clear(Vec<D> p, double radius) const {
    bool any = false;
    for_each_within(p, radius, [&](std::size_t, Vec<D>) { any = true; });
    return !any;
  }

 private:
  static int index(double offset, double inv, int n) {
    return std::clamp(static_cast<int>(offset * inv), 0, n - 1);
  }
  std::size_t cell(Vec<D> p) const {  // x fastest
    std::size_t c = static_cast<std::size_t>(index(p[D - 1] - lo_[D - 1], inv_[D - 1], n_[D - 1]));
    for (int k = D - 2; k >= 0; --k) c = c * n_[k] + index(p[k] - lo_[k], inv_[k], n_[k]);
    return c;
  }
  // The cells c - 1 .. c + 1 along one axis, wrapped or cut at the ends, each once.
  static int block(int c, int n, bool periodic, int* out) {
    if (periodic && n <= 3) {
      for (int k = 0; k < n; ++k) out[k] = k;
      return n;
    }
    int count = 0;
    for (int k = c - 1; k <= c + 1; ++k) {
      if (periodic)
        out[count++] = (k + n) % n;
      else if (k >= 0 && k < n)
        out[count++] = k;
    }
    return count;
  }

  Vec<D> lo_, inv_ = filled<D>(1.0);
  Domain<D> wrap_;
  std::array<int, D> n_{};
  std::vector<std::int32_t> head_, next_;
  std::vector<Vec<D>> points_;
};

}  // namespace isph
