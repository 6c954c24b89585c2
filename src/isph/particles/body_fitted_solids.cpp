#include "isph/particles/body_fitted_solids.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "isph/particles/packing.hpp"
#include "isph/particles/point_hash.hpp"

namespace isph {

namespace {

constexpr double least_spacing = 0.75;  // in dx: the closest two points of the layout may be
constexpr double surface_gap = 0.5;     // in dx: how far inside (solid) or outside (fluid) a surface a point stays
constexpr double parting = 0.8;         // in dx: the packing parts closer pairs to this
constexpr double lattice_share = 0.1;   // about the share of the work before the packing

// The signed distance of x from a placed body across periodic sides; more than `reach` past its bounding
// radius, only that lower bound.
double distance_from(const Domain<3>& domain, const PlacedSolid& body, Vec3 x, double reach) {
  const Vec3 s = domain.separation(x, body.centre);
  const double beyond = norm(s) - body.shape->bounding_radius();
  return beyond > reach ? beyond : body.signed_distance(body.centre + s);
}

// A lattice point, the body nearest it and its signed distance from that body.
struct LatticePoint {
  Vec3 at;
  int body;
  double distance;
};

}  // namespace

std::vector<Vec3> pack_about_solids(const Domain<3>& domain, double dx, double support,
                                    const std::vector<PlacedSolid>& bodies, const std::vector<Vec3>& lattice_points,
                                    const std::function<void(double)>& progress) {
  if (bodies.empty()) return lattice_points;
  const double band = support + dx;  // the packed band: solid and fluid points this near a surface
  std::vector<LatticePoint> lattice;
  lattice.reserve(lattice_points.size());
  for (std::size_t i = 0; i < lattice_points.size(); ++i) {
    if (progress && i % 4096 == 0) progress(lattice_share * static_cast<double>(i) / lattice_points.size());
    const Vec3 p = lattice_points[i];
    LatticePoint q{p, -1, std::numeric_limits<double>::infinity()};
    for (std::size_t b = 0; b < bodies.size(); ++b) {
      const double d = distance_from(domain, bodies[b], p, band);
      if (d < q.distance) q = {p, static_cast<int>(b), d};
    }
    lattice.push_back(q);
  }

  // Each body's solid: the deep lattice points below the band, then those of the band deepest first to
  // round(volume / dx^3) in all, so that the shallowest of an excess go to the fluid and the nearest fluid
  // points make up a deficit.
  std::vector<int> region(lattice.size(), fluid_point);
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    long deep = 0;
    std::vector<std::size_t> near;  // body b's points within the band
    for (std::size_t i = 0; i < lattice.size(); ++i) {
      if (lattice[i].body != static_cast<int>(b)) continue;
      if (lattice[i].distance <= -band)
        ++deep;
      else if (lattice[i].distance < band)
        near.push_back(i);
    }
    std::sort(near.begin(), near.end(), [&](std::size_t i, std::size_t k) {
      return lattice[i].distance < lattice[k].distance || (lattice[i].distance == lattice[k].distance && i < k);
    });
    const long wanted = std::lround(bodies[b].shape->volume() / (dx * dx * dx)) - deep;
    const long solid = std::clamp<long>(wanted, 0, static_cast<long>(near.size()));
    for (long k = 0; k < solid; ++k) region[near[static_cast<std::size_t>(k)]] = static_cast<int>(b);
  }
  std::vector<PackedPoint<3>> points;
  points.reserve(lattice.size());
  for (std::size_t i = 0; i < lattice.size(); ++i) {
    const bool near = std::abs(lattice[i].distance) < band;
    points.push_back({lattice[i].at, near ? region[i] : held_point, surface_gap * dx});
  }
  Packing packing{dx, support / 3.0};  // the quintic of that support
  packing.fluid_clearance = surface_gap * dx;
  packing.parting = parting;
  pack(domain, bodies, packing, points, [&](double share) {
    if (progress) progress(lattice_share + (1.0 - lattice_share) * share);
  });

  // Whatever the packing left too close to a point kept goes, the held points kept first.
  PointHash<3> kept(Vec3{}, {domain.width, domain.height, domain.depth}, domain, dx);
  std::vector<Vec3> out;
  for (const bool free : {false, true})
    for (const auto& p : points)
      if ((p.region != held_point) == free && kept.clear(p.at, least_spacing * dx)) {
        kept.add(p.at);
        out.push_back(p.at);
      }
  return out;
}

}  // namespace isph
