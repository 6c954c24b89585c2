#include "isph/particles/packing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "isph/boundaries/points.hpp"
#include "isph/boundaries/walls.hpp"
#include "isph/core/parallel.hpp"
#include "isph/kernels/kernels.hpp"
#include "isph/neighbours/cell_grid.hpp"
#include "isph/particles/point_hash.hpp"

namespace isph {

namespace {

constexpr double background = 0.1;  // b of the pressure e_i + e_j + 2 b, in units of psi_0
constexpr double skin = 0.5;        // in dx: the lists reach this past the support
constexpr double most_step = 0.1;   // in dx: the longest step of one iteration

// The points a step sees, their images through the sides of the box (each one sign * parent + offset, so
// that it follows its parent), and for the first `rows` points their neighbours within support + skin.
template <int D>
class Cloud {
 public:
  Cloud(const Domain<D>& domain, double reach) : box_(domain), reach_(reach) {
    grid_.reset(filled<D>(-reach), make_vec<D>([&](int k) { return domain.length(k) + reach; }), reach);
  }
  void rebuild(const std::vector<Vec<D>>& x, std::size_t rows) {
    pts_.reset(x);
    box_.add_images(pts_, reach_);
    sign_.assign(pts_.n_images(), {});
    offset_.assign(pts_.n_images(), {});
    for (std::size_t k = 0; k < pts_.n_images(); ++k) {
      const std::size_t j = pts_.n_real + k;
      sign_[k] = pts_.reflect[j];
      offset_[k] = pts_.position[j] - times(sign_[k], x[pts_.parent[j]]);
    }
    grid_.bin(pts_.position);
    start_.assign(rows + 1, 0);
    near_.clear();
    for (std::size_t i = 0; i < rows; ++i) {
      grid_.for_each_near(pts_.position[i], [&](std::int32_t j) {
        if (j != static_cast<std::int32_t>(i) && norm(pts_.position[i] - pts_.position[j]) < reach_)
          near_.push_back(j);
      });
      start_[i + 1] = near_.size();
    }
  }
  void move(const std::vector<Vec<D>>& x, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) pts_.position[i] = x[i];
    for (std::size_t k = 0; k < sign_.size(); ++k) {
      const std::size_t j = pts_.n_real + k;
      pts_.position[j] = times(sign_[k], x[pts_.parent[j]]) + offset_[k];
    }
  }
  // f(j, parent of j, r_ij) over the neighbours of row i.
  template <class F>
  void for_each_neighbour(std::size_t i, F&& f) const {
    for (std::size_t k = start_[i]; k < start_[i + 1]; ++k) {
      const std::int32_t j = near_[k];
      f(pts_.parent[j], pts_.position[i] - pts_.position[j]);
    }
  }

 private:
  MirrorBox<D> box_;
  double reach_;
  Points<D> pts_;
  CellGrid<D> grid_;
  std::vector<Vec<D>> sign_, offset_;
  std::vector<std::size_t> start_;
  std::vector<std::int32_t> near_;
};

// Back inside its region: dx/2 from the walls, into [0, L) along periodic axes, and out of every body by the
// clearance (a fluid point) or deeper than its depth inside its body (a solid point).
template <int D>
Vec<D> kept_inside(const Domain<D>& domain, const std::vector<Placed<D>>& bodies, const Packing& packing,
                   const PackedPoint<D>& point, Vec<D> p) {
  const double m = 0.5 * packing.dx;
  for (int k = 0; k < D; ++k)
    if (!domain.periodic(k)) p[k] = std::clamp(p[k], m, domain.length(k) - m);
  if (point.region >= 0) {
    const SurfaceNear<D> c = surface_near(domain, bodies[point.region], p);
    if (c.distance > -point.depth) p -= (c.distance + point.depth) * c.normal;
    return domain.wrap(p);
  }
  for (const auto& b : bodies) {
    if (norm(domain.separation(p, b.centre)) > b.shape->bounding_radius() + packing.fluid_clearance) continue;
    const SurfaceNear<D> c = surface_near(domain, b, p);
    if (c.distance < packing.fluid_clearance) p += (packing.fluid_clearance - c.distance) * c.normal;
  }
  return domain.wrap(p);
}

// The points a packing needs, free ones first, then the held ones whose psi they change, then the held ones
// those psi sum over (the free ones allowed to drift 2 dx): `index` into the layout's points.
struct Tiers {
  std::vector<std::size_t> index;
  std::size_t free = 0, rows = 0;  // index[0, free) free, index[0, rows) with psi
};
template <int D>
Tiers tiers(const Domain<D>& domain, const std::vector<PackedPoint<D>>& points, double support, double dx) {
  const double psi_reach = support + 2.0 * dx, sum_reach = psi_reach + support + dx;
  PointHash<D> hash(Vec<D>{}, make_vec<D>([&](int k) { return domain.length(k); }), domain, sum_reach);
  for (const auto& p : points) hash.add(p.at);
  std::vector<int> tier(points.size(), 3);  // 3: not needed
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].region != held_point) {
      tier[i] = 0;
      hash.for_each_within(points[i].at, sum_reach, [&](std::size_t k, Vec<D> d) {
        tier[k] = std::min(tier[k], norm(d) < psi_reach ? 1 : 2);
      });
    }
  Tiers t;
  for (int level = 0; level < 3; ++level) {
    for (std::size_t i = 0; i < points.size(); ++i)
      if (tier[i] == level) t.index.push_back(i);
    if (level == 0) t.free = t.index.size();
    if (level == 1) t.rows = t.index.size();
  }
  return t;
}

}  // namespace

template <int D>
void pack(const Domain<D>& domain, const std::vector<Placed<D>>& bodies, const Packing& packing,
          std::vector<PackedPoint<D>>& points, const std::function<void(double)>& progress) {
  const QuinticSpline<D> kernel(packing.h);
  const double dx = packing.dx, support = kernel.support();
  const Tiers t = tiers(domain, points, support, dx);
  const std::vector<std::size_t>& global = t.index;
  const std::size_t n_free = t.free, n_rows = t.rows;
  if (n_free == 0) return;

  std::vector<Vec<D>> x(global.size()), shift(n_free), since(n_free);
  for (std::size_t k = 0; k < global.size(); ++k) x[k] = points[global[k]].at;
  const double psi_0 = lattice_number_density(kernel, dx), w_0 = kernel.W(0.0);
  const double gain = packing.gain * kernel.h * kernel.h / psi_0, parting = packing.parting * dx;
  Cloud<D> cloud(domain, support + skin * dx);
  cloud.rebuild(x, n_rows);
  std::vector<double> e(global.size(), 0.0);  // psi / psi_0 - 1, zero past the rows
  for (int it = 0; it < packing.iterations; ++it) {
    if (progress) progress(static_cast<double>(it) / packing.iterations);
    for_each_particle(n_rows, [&](std::size_t i) {
      double psi = w_0;
      cloud.for_each_neighbour(i, [&](std::int32_t, Vec<D> rij) {
        const double r = norm(rij);
        if (r < support) psi += kernel.W(r);
      });
      e[i] = psi / psi_0 - 1.0;
    });
    // Down the gradient of sum (psi / psi_0 - 1)^2, with the background b: -gain sum_j (e_i + e_j + 2 b)
    // dW_ij.
    for_each_particle(n_free, [&](std::size_t i) {
      Vec<D> g;
      cloud.for_each_neighbour(i, [&](std::int32_t j, Vec<D> rij) {
        const double r = norm(rij);
        if (r > 0.0 && r < support) g += ((e[i] + e[j] + 2.0 * background) * kernel.dW(r) / r) * rij;
      });
      Vec<D> s = -gain * g;
      if (parting > 0.0)  // pairs closer than the parting spacing pushed apart, half the shortfall each
        cloud.for_each_neighbour(i, [&](std::int32_t, Vec<D> rij) {
          const double r = norm(rij);
          if (r > 0.0 && r < parting) s += (0.5 * (parting - r) / r) * rij;
        });
      if (norm(s) > most_step * dx) s = (most_step * dx / norm(s)) * s;
      const Vec<D> to = kept_inside(domain, bodies, packing, points[global[i]], x[i] + s);
      shift[i] = domain.separation(to, x[i]);
    });
    for (std::size_t i = 0; i < n_free; ++i) {
      x[i] += shift[i];  // unwrapped until the next rebuild, so that the lists' distances stay whole
      since[i] += shift[i];
    }
    const double moved = max_over(n_free, [&](std::size_t i) { return norm(since[i]); });
    if (2.0 * moved > skin * dx) {
      for (std::size_t i = 0; i < n_free; ++i) x[i] = domain.wrap(x[i]);
      cloud.rebuild(x, n_rows);
      std::fill(since.begin(), since.end(), Vec<D>{});
    } else {
      cloud.move(x, n_free);
    }
  }
  for (std::size_t k = 0; k < n_free; ++k) points[global[k]].at = domain.wrap(x[k]);
}

template void pack<2>(const Domain<2>&, const std::vector<PlacedShape>&, const Packing&,
                      std::vector<PackedPoint<2>>&, const std::function<void(double)>&);
template void pack<3>(const Domain<3>&, const std::vector<PlacedSolid>&, const Packing&,
                      std::vector<PackedPoint<3>>&, const std::function<void(double)>&);

}  // namespace isph
