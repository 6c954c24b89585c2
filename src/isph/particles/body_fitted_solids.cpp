#include "isph/particles/body_fitted_solids.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <cstdio>
#include <cstdlib>

#include "isph/particles/layout.hpp"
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
  const double beyond = norm(s) - bounding_radius(body);
  return beyond > reach ? beyond : body.signed_distance(body.centre + s);
}

// A lattice point, the body nearest it and its signed distance from that body.
struct LatticePoint {
  Vec3 at;
  int body;
  double distance;
};

}  // namespace

std::vector<Vec3> body_fitted_positions(const Domain<3>& domain, double dx, double support,
                                        const std::vector<PlacedSolid>& bodies,
                                        const std::function<void(double)>& progress) {
  const double band = support + dx;  // the packed band: solid and fluid points this near a surface
  std::array<LatticeAxis, 3> axes;
  for (int k = 0; k < 3; ++k) axes[k] = lattice_axis(domain.length(k), dx, domain.periodic(k));
  std::vector<LatticePoint> lattice;
  lattice.reserve(static_cast<std::size_t>(axes[0].count) * axes[1].count * axes[2].count);
  for (int l = 0; l < axes[2].count; ++l) {
    if (progress) progress(lattice_share * l / axes[2].count);
    for (int j = 0; j < axes[1].count; ++j)
      for (int i = 0; i < axes[0].count; ++i) {
        const Vec3 p{(i + 0.5) * axes[0].spacing, (j + 0.5) * axes[1].spacing, (l + 0.5) * axes[2].spacing};
        LatticePoint q{p, -1, std::numeric_limits<double>::infinity()};
        for (std::size_t b = 0; b < bodies.size(); ++b) {
          const double d = distance_from(domain, bodies[b], p, band);
          if (d < q.distance) q = {p, static_cast<int>(b), d};
        }
        lattice.push_back(q);
      }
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
    const long wanted = std::lround(bodies[b].solid->volume() / (dx * dx * dx)) - deep;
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
  if (std::getenv("ISPH_DEBUG")) {
    long free_solid = 0, free_fluid = 0, held = 0;
    for (const auto& p : points) (p.region == held_point ? held : p.region >= 0 ? free_solid : free_fluid)++;
    PointHash<3> all(Vec3{}, {domain.width, domain.height, domain.depth}, domain, dx);
    for (const auto& p : points) all.add(p.at);
    int hist[8] = {};
    for (std::size_t i = 0; i < points.size(); ++i) {
      double nearest = 1.0;
      all.for_each_within(points[i].at, dx, [&](std::size_t j, Vec3 d) { if (j != i) nearest = std::min(nearest, norm(d) / dx); });
      if (nearest < 0.8) hist[std::min(7, int(nearest / 0.1))]++;
      if (nearest < 0.75 && points[i].region != held_point) std::fprintf(stderr, "close %.3f region %d phi %.3f\n", nearest, points[i].region, (norm(domain.separation(points[i].at, bodies[0].centre)) - bounding_radius(bodies[0])) / dx);
    }
    for (int k = 0; k < 8; ++k) std::fprintf(stderr, "nearest [%.1f, %.1f): %d\n", 0.1 * k, 0.1 * k + 0.1, hist[k]);
    std::fprintf(stderr, "points %zu kept %zu held %ld free solid %ld free fluid %ld\n", points.size(), out.size(), held, free_solid, free_fluid);
  }
  return out;
}

}  // namespace isph
