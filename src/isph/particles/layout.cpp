#include "isph/particles/layout.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <limits>
#include <cmath>
#include <numbers>

#include "isph/core/errors.hpp"
#include "isph/kernels/kernels.hpp"
#include "isph/particles/body_fitted.hpp"
#include "isph/particles/body_fitted_solids.hpp"
#include "isph/particles/sphere_shells.hpp"

namespace isph {

namespace {

// The body whose shape holds p; a particle on the outline belongs to the body (the rings at k dx put one
// there, notes §2), to within 1e-9 of the body's size.
template <int D>
std::int32_t owner(const Model<D>& c, const std::vector<BodyShape<D>>& shapes, Vec<D> p) {
  for (std::size_t b = 0; b < c.bodies.size(); ++b) {
    const Vec<D> s = to_body(c.domain.separation(p, c.bodies[b].center), initial_orientation(c.bodies[b]));
    if (shapes[b].signed_distance(s) <= 1e-9 * shapes[b].bounding_radius())
      return static_cast<std::int32_t>(b);
  }
  return fluid_phase;
}

// At least dx/2 from every wall; along a periodic axis, inside [0, length).
bool clear_of_walls(const Model<2>& c, Vec2 p) {
  const double m = 0.5 * c.dx() - 1e-12;
  const bool in_x =
      c.domain.periodic_x() ? p.x >= 0.0 && p.x < c.domain.width : p.x >= m && p.x <= c.domain.width - m;
  const bool in_y =
      c.domain.periodic_y() ? p.y >= 0.0 && p.y < c.domain.height : p.y >= m && p.y <= c.domain.height - m;
  return in_x && in_y;
}

// Radial spacing: as close to dx as lets a whole number of rings fit inside the first body's radius (the
// paper: "the radial spacing is chosen such that 10 circles fit inside the disk"), so that no ring falls on
// the outline when d/dx is odd; it is dx itself when d/(2 dx) is a whole number (d/dx = 18).
double radial_spacing(const Model<2>& c) {
  if (c.bodies.empty()) return c.dx();
  const double radius = 0.5 * c.bodies[0].diameter;
  const double rings_inside = std::max(1.0, std::round(radius / c.dx()));
  return radius / rings_inside;
}

// The rings cover the disk about the centre that reaches the farthest corner: their work grows as r^2.
template <class F>
void each_ring_point(const Model<2>& c, F&& add, const std::function<void(double)>& progress) {
  const double dx = c.dx(), dr = radial_spacing(c);
  const Vec2 centre =
      c.bodies.empty() ? Vec2{0.5 * c.domain.width, 0.5 * c.domain.height} : c.bodies[0].center;
  const double reach = std::hypot(std::max(centre.x, c.domain.width - centre.x),
                                  std::max(centre.y, c.domain.height - centre.y));
  if (c.numerics.ring_offset == 0.0) add(centre);  // the paper's centre particle
  for (int k = 1;; ++k) {
    const double r = (k - c.numerics.ring_offset) * dr;
    if (r > reach) break;
    if (progress) progress((r / reach) * (r / reach));
    const int count = std::max(1, static_cast<int>(std::lround(2.0 * std::numbers::pi * r / dx)));
    for (int m = 0; m < count; ++m) {
      const double angle = 2.0 * std::numbers::pi * m / count;
      add(centre + r * Vec2{std::cos(angle), std::sin(angle)});
    }
  }
}

// The outer shells a sphere gets (sphere_shells.hpp): one kernel support of them (3 dx), fewer where a wall
// or another body is nearer, so that the outermost keeps dx/2 from the walls and half the gap to the others.
int outer_shell_count(const Model<3>& c, std::size_t b) {
  const BodySpec<3>& sphere = c.bodies[b];
  const double radius = 0.5 * sphere.diameter;
  double room = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k)
    if (!c.domain.periodic(k))
      room = std::min({room, sphere.center[k] - radius, c.domain.length(k) - sphere.center[k] - radius});
  for (std::size_t o = 0; o < c.bodies.size(); ++o)
    if (o != b)
      room = std::min(room, 0.5 * (norm(c.domain.separation(c.bodies[o].center, sphere.center)) - radius -
                                   shape_of(c.bodies[o], o).bounding_radius()));
  return std::clamp(static_cast<int>(std::floor(room / c.dx() + 1e-9)), 0, 3);
}

// Replaces the lattice about sphere b by its shells: the lattice points within R + K dx of its centre go
// (K outer shells), the shells come in, and the lattice points closer than 0.75 dx to the outermost shell go
// too, so that no two points are closer than that.
void fit_sphere(const Model<3>& c, std::size_t b, std::vector<Vec3>& positions) {
  const double dx = c.dx(), radius = 0.5 * c.bodies[b].diameter;
  const Vec3 centre = c.bodies[b].center;
  const int outer = outer_shell_count(c, b);
  const SphereShells shells = sphere_shells(radius, dx, outer);
  const double cutoff = radius + outer * dx, band = cutoff + 0.75 * dx;
  const std::vector<Vec3>& outermost = outer > 0 ? shells.outer.back() : shells.solid.front();
  const double clearance2 = 0.75 * dx * 0.75 * dx;
  std::erase_if(positions, [&](Vec3 p) {
    const Vec3 s = c.domain.separation(p, centre);
    const double r = norm(s);
    if (r < cutoff) return true;
    if (r >= band) return false;
    return std::any_of(outermost.begin(), outermost.end(), [&](Vec3 q) { return norm2(s - q) < clearance2; });
  });
  const Quaternion turn = initial_orientation(c.bodies[b]);
  auto add = [&](Vec3 s) { positions.push_back(c.domain.wrap(centre + to_world(s, turn))); };
  for (const auto* layers : {&shells.solid, &shells.outer})
    for (const auto& shell : *layers)
      for (Vec3 s : shell) add(s);
}

template <class F>
void each_lattice_point(const Model<2>& c, F&& add, const std::function<void(double)>& progress) {
  const LatticeAxis ax = lattice_axis(c.domain.width, c.dx(), c.domain.periodic_x());
  const LatticeAxis ay = lattice_axis(c.domain.height, c.dx(), c.domain.periodic_y());
  for (int j = 0; j < ay.count; ++j) {
    if (progress) progress(static_cast<double>(j) / ay.count);
    for (int i = 0; i < ax.count; ++i) add(Vec2{(i + 0.5) * ax.spacing, (j + 0.5) * ay.spacing});
  }
}

// The points of a layout as they come, a share's alone kept: positions and ids (the index of the point
// among all the layout's).
template <int D>
struct SharedPoints {
  LayoutShare share;
  std::vector<Vec<D>> positions;
  std::vector<std::int32_t> ids;
  std::int64_t count = 0;  // the points so far, the share's and the others'
  void add(Vec<D> p) {
    if (share.keeps(count)) {
      positions.push_back(p);
      ids.push_back(static_cast<std::int32_t>(count));
    }
    ++count;
  }
  void add_all(const std::vector<Vec<D>>& points) {
    for (Vec<D> p : points) add(p);
  }
};

// Particles at these points with their phases and ids; fields other than position, phase, id and the unit
// psi, density and viscosity are zeroed.
template <int D, class Phase>
ParticleSet<D> particles_at(const SharedPoints<D>& points, Phase&& phase_of) {
  const std::vector<Vec<D>>& positions = points.positions;
  ParticleSet<D> particles;
  particles.resize(positions.size());
  for (std::size_t i = 0; i < positions.size(); ++i) {
    particles.position[i] = positions[i];
    particles.phase[i] = phase_of(positions[i]);
    particles.id[i] = points.ids[i];
    particles.number_density[i] = 1.0;
    particles.density[i] = 1.0;
    particles.viscosity[i] = 1.0;
  }
  return particles;
}

}  // namespace

LatticeAxis lattice_axis(double length, double dx, bool periodic) {
  if (!periodic) return {static_cast<int>(std::floor(length / dx + 1e-9)), dx};
  const int count = std::max(1, static_cast<int>(std::lround(length / dx)));
  return {count, length / count};
}

double layout_size_estimate(const Model<2>& c) {
  const double dx = c.dx();
  const double spacing = c.numerics.layout == Layout::rings ? radial_spacing(c) : dx;
  return std::floor(c.domain.width / dx + 1e-9) * std::floor(c.domain.height / spacing + 1e-9);
}

double layout_size_estimate(const Model<3>& c) {
  const double dx = c.dx();
  return std::floor(c.domain.width / dx + 1e-9) * std::floor(c.domain.height / dx + 1e-9) *
         std::floor(c.domain.depth / dx + 1e-9);
}

ParticleSet<3> make_layout(const Model<3>& c, const std::function<void(double)>& progress, LayoutShare share) {
  if (c.numerics.layout == Layout::rings)
    throw InputError("numerics.layout = \"rings\": a 3D case takes \"lattice\" (the rings circle a disk)");
  std::vector<Solid> shapes;
  for (std::size_t b = 0; b < c.bodies.size(); ++b) shapes.push_back(shape_of(c.bodies[b], b));
  std::array<LatticeAxis, 3> axes;
  for (int k = 0; k < 3; ++k) axes[k] = lattice_axis(c.domain.length(k), c.dx(), c.domain.periodic(k));
  const bool fitted = c.numerics.layout == Layout::body_fitted;
  SharedPoints<3> points{fitted ? LayoutShare{} : share, {}, {}, 0};  // a fitted layout's share taken at the end
  const auto lattice_points = static_cast<std::size_t>(axes[0].count) * axes[1].count * axes[2].count;
  points.positions.reserve(lattice_points / static_cast<std::size_t>(points.share.parts) + 1);
  points.ids.reserve(points.positions.capacity());
  const double lattice_share = fitted ? 0.1 : 1.0;  // of the progress, the rest the packing's
  for (int l = 0; l < axes[2].count; ++l) {
    if (progress) progress(lattice_share * l / axes[2].count);
    for (int j = 0; j < axes[1].count; ++j)
      for (int i = 0; i < axes[0].count; ++i)
        points.add({(i + 0.5) * axes[0].spacing, (j + 0.5) * axes[1].spacing, (l + 0.5) * axes[2].spacing});
  }
  if (fitted) {
    std::vector<Vec3>& positions = points.positions;
    // Every solid but the spheres packed into the lattice; the spheres on their shells, whose drag is nearer
    // the reference than on a packed lattice (docs/decisions.md, "Bodies in three dimensions": "Layout").
    std::vector<PlacedSolid> packed;
    for (std::size_t b = 0; b < c.bodies.size(); ++b)
      if (c.bodies[b].shape != SolidKind::sphere)
        packed.push_back({&shapes[b], c.bodies[b].center, initial_orientation(c.bodies[b])});
    // The packing measures psi with the quintic kernel of the case's h, whatever kernel the case uses.
    positions = pack_about_solids(c.domain, c.dx(), kernel_support(KernelKind::quintic, c.h()), packed, positions,
                                  [&](double share) { if (progress) progress(lattice_share + (1.0 - lattice_share) * share); });
    for (std::size_t b = 0; b < c.bodies.size(); ++b)
      if (c.bodies[b].shape == SolidKind::sphere) fit_sphere(c, b, positions);
    const std::vector<Vec3> all = std::move(positions);
    points = SharedPoints<3>{share, {}, {}, 0};
    points.add_all(all);
  }
  return particles_at(points, [&](Vec3 p) { return owner(c, shapes, p); });
}

ParticleSet<2> make_layout(const Model<2>& c, const std::function<void(double)>& progress, LayoutShare share) {
  std::vector<Shape> shapes;
  for (std::size_t b = 0; b < c.bodies.size(); ++b) shapes.push_back(shape_of(c.bodies[b], b));
  SharedPoints<2> points{share, {}, {}, 0};
  auto add = [&](Vec2 p) {
    if (clear_of_walls(c, p)) points.add(p);
  };
  if (c.numerics.layout == Layout::rings) {
    each_ring_point(c, add, progress);
  } else if (c.numerics.layout == Layout::lattice) {
    each_lattice_point(c, add, progress);
  } else {
    std::vector<PlacedShape> placed;
    for (std::size_t b = 0; b < c.bodies.size(); ++b)
      placed.push_back({&shapes[b], c.bodies[b].center, c.bodies[b].angle});
    // The packing measures psi with the quintic kernel of the case's h, whatever kernel the case uses.
    points.add_all(body_fitted_positions(c.domain, c.dx(), kernel_support(KernelKind::quintic, c.h()), placed,
                                         progress));
  }
  return particles_at(points, [&](Vec2 p) { return owner(c, shapes, p); });
}

}  // namespace isph
