#include "isph/particles/body_fitted.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "isph/particles/body_layers.hpp"
#include "isph/particles/layout.hpp"
#include "isph/particles/packing.hpp"
#include "isph/particles/point_hash.hpp"

namespace isph {

namespace {

constexpr double least_spacing = 0.7;  // in dx: the closest two points of the layout may be
constexpr double keep_spacing = 0.75;  // in dx: a candidate this close to a kept point is dropped
constexpr double lattice_share = 0.2;  // about the share of the work before the packing

// The signed distance of x from a placed body across periodic sides; more than `reach` past its bounding
// radius, only that lower bound.
double distance_from(const Domain<2>& domain, const PlacedShape& body, Vec2 x, double reach) {
  const Vec2 s = domain.separation(x, body.centre);
  const double beyond = norm(s) - body.shape->bounding_radius();
  return beyond > reach ? beyond : body.signed_distance(body.centre + s);
}

// The distance from the nearest wall (periodic sides have none).
double wall_distance(const Domain<2>& domain, Vec2 p) {
  double d = std::numeric_limits<double>::infinity();
  if (!domain.periodic_x()) d = std::min({d, p.x, domain.width - p.x});
  if (!domain.periodic_y()) d = std::min({d, p.y, domain.height - p.y});
  return d;
}

// At least dx/2 from every wall; along a periodic axis, inside [0, length).
bool clear_of_walls(const Domain<2>& domain, double dx, Vec2 p) {
  const bool in_x = !domain.periodic_x() || (p.x >= 0.0 && p.x < domain.width);
  const bool in_y = !domain.periodic_y() || (p.y >= 0.0 && p.y < domain.height);
  return in_x && in_y && wall_distance(domain, p) >= 0.5 * dx - 1e-12;
}

// The candidates of a layout in the order they are taken, each taken unless a point already taken lies
// closer than its spacing.
class Candidates {
 public:
  Candidates(const Domain<2>& domain, double dx)
      : domain_(domain), dx_(dx), taken_({0.0, 0.0}, {domain.width, domain.height}, domain, dx) {}
  bool take(PackedPoint<2> p, double spacing) {
    if (!clear_of_walls(domain_, dx_, p.at) || !taken_.clear(p.at, spacing * dx_)) return false;
    taken_.add(p.at);
    points_.push_back(p);
    return true;
  }
  std::vector<PackedPoint<2>>& points() { return points_; }

 private:
  const Domain<2>& domain_;
  double dx_;
  PointHash<2> taken_;
  std::vector<PackedPoint<2>> points_;
};

}  // namespace

std::vector<Vec2> body_fitted_positions(const Domain<2>& domain, double dx, double support,
                                        const std::vector<PlacedShape>& bodies,
                                        const std::function<void(double)>& progress) {
  const int outer_count = std::max(1, static_cast<int>(std::ceil(support / dx - 1e-9)));
  const double zone = outer_count * dx;    // the layered zone about a body: phi < zone
  const double transition = support + dx;  // past the zone: the lattice points that are packed
  const double reach = zone + transition;  // how far from a body its distance is needed exactly
  std::vector<BodyLayers> layers;
  for (const auto& b : bodies) layers.push_back(body_layers(*b.shape, dx, outer_count));
  Candidates candidates(domain, dx);

  // The solid points: the layer on which the outline lies held, the deeper ones packed inside the body.
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    for (const Vec2 s : layers[b].held)
      candidates.take({domain.wrap(bodies[b].to_world(s)), held_point}, least_spacing);
    for (const DeepPoint& s : layers[b].deep)
      candidates.take({domain.wrap(bodies[b].to_world(s.at)), static_cast<int>(b), s.depth}, least_spacing);
  }
  // The outer layers, shallow ones first, each point for the body nearest it; held unless another body or a
  // wall is near.
  for (int m = 1; m <= outer_count; ++m)
    for (std::size_t b = 0; b < bodies.size(); ++b)
      for (const Vec2 s : layers[b].outer[m - 1]) {
        const Vec2 p = domain.wrap(bodies[b].to_world(s));
        const double own = (m - 0.5) * dx;
        double other = std::numeric_limits<double>::infinity();
        bool nearest = true;
        for (std::size_t c = 0; c < bodies.size() && nearest; ++c) {
          if (c == b) continue;
          const double d = distance_from(domain, bodies[c], p, reach);
          nearest = d > own || (d == own && b < c);
          other = std::min(other, d);
        }
        const bool disturbed = other < reach || wall_distance(domain, p) < support;
        if (nearest) candidates.take({p, disturbed ? fluid_point : held_point}, keep_spacing);
      }
  // The lattice outside the bodies: inside a layered zone only where it fills a gap, packed near the zones.
  const LatticeAxis ax = lattice_axis(domain.width, dx, domain.periodic_x());
  const LatticeAxis ay = lattice_axis(domain.height, dx, domain.periodic_y());
  for (int j = 0; j < ay.count; ++j) {
    if (progress) progress(lattice_share * j / ay.count);
    for (int i = 0; i < ax.count; ++i) {
      const Vec2 p{(i + 0.5) * ax.spacing, (j + 0.5) * ay.spacing};
      double nearest = std::numeric_limits<double>::infinity();
      for (const auto& b : bodies) nearest = std::min(nearest, distance_from(domain, b, p, reach));
      if (nearest >= 0.5 * dx)
        candidates.take({p, nearest < reach ? fluid_point : held_point}, nearest < zone ? keep_spacing : 0.0);
    }
  }

  Packing packing{dx, support / 3.0};  // the quintic of that support
  packing.fluid_clearance = 0.5 * dx;
  pack(domain, bodies, packing, candidates.points(), [&](double share) {
    if (progress) progress(lattice_share + (1.0 - lattice_share) * share);
  });

  // Whatever the packing left too close to a point kept goes, the held points kept first.
  Candidates kept(domain, dx);
  for (const bool free : {false, true})
    for (const auto& p : candidates.points())
      if ((p.region != held_point) == free) kept.take(p, least_spacing);
  std::vector<Vec2> out;
  for (const auto& p : kept.points()) out.push_back(p.at);
  return out;
}

}  // namespace isph
