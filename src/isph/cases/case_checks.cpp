#include "isph/cases/case_checks.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <limits>
#include <vector>

#include "isph/cases/case_keys.hpp"
#include "isph/cases/toml_values.hpp"
#include "isph/contact/gap.hpp"
#include "isph/contact/solid_gap.hpp"
#include "isph/core/expression.hpp"
#include "isph/kernels/kernels.hpp"

namespace isph {
namespace {

constexpr double kSlack = 1e-9;  // relative: a gap of exactly dx, up to rounding, is enough

[[noreturn]] void fail(const Origins& origins, const std::string& key, const std::string& message) {
  throw InputError(located(origins, key, message));
}

template <int D>
void check_ranges(const Model<D>& c, const Origins& origins) {
  for (const KeySpec<D>& spec : keys<D>()) {
    const std::size_t count = spec.section == "bodies" ? c.bodies.size() : 1;
    for (std::size_t body = 0; spec.range && body < count; ++body) {
      if (spec.range->contains(spec.number(c, body))) continue;
      const std::string key = key_path(spec, std::to_string(body));
      fail(origins, key,
           fmt::format("{} = {} is out of range: it must be {} ({})", key, spec.show(c, body),
                       spec.range->text(), spec.meaning));
    }
  }
  if (c.numerics.dt_min >= c.numerics.dt_max)
    fail(origins, "numerics.dt_min",
         fmt::format("numerics.dt_min = {} must be less than numerics.dt_max = {}", c.numerics.dt_min,
                     c.numerics.dt_max));
}

// Periodic sides come in pairs, a wall moves along itself only, and a periodic length holds the images of
// one kernel support on each side.
template <int D>
void check_sides(const Model<D>& c, const Origins& origins) {
  const auto& sides = c.domain.sides;
  for (int axis = 0; axis < D; ++axis) {
    const SideIndex a = low_side(axis), b = high_side(axis);
    if ((sides[a].kind == SideKind::periodic) != (sides[b].kind == SideKind::periodic)) {
      const SideIndex lone = sides[a].kind == SideKind::periodic ? a : b;
      const SideIndex other = lone == a ? b : a;
      fail(origins, fmt::format("boundaries.{}", side_names[lone]),
           fmt::format("boundaries.{} = \"periodic\" must pair with boundaries.{} = \"periodic\"",
                       side_names[lone], side_names[other]));
    }
  }
  for (int s = 0; s < 2 * D; ++s) {
    const Vec<D> u = sides[s].velocity;
    if (u[s / 2] != 0.0)  // side s bounds axis s / 2
      fail(origins, fmt::format("boundaries.{}", side_names[s]),
           fmt::format(
               "boundaries.{}.velocity = {}: a wall moves along itself only; its normal component "
               "must be 0",
               side_names[s], show(u)));
  }
  if (!c.domain.any_periodic()) return;
  if (c.numerics.layout == Layout::rings)
    fail(origins, "numerics.layout",
         "numerics.layout = \"rings\" does not tile a periodic side: use \"body_fitted\" or \"lattice\" with "
         "periodic "
         "boundaries");
  const double support = kernel_support(c.numerics.kernel, c.h());
  constexpr std::array<std::string_view, 3> extent{"width", "height", "depth"};
  for (int axis = 0; axis < D; ++axis)
    if (c.domain.periodic(axis) && c.domain.length(axis) < 2.0 * support)
      fail(origins, fmt::format("domain.{}", extent[axis]),
           fmt::format("domain.{} = {} is shorter than two kernel supports ({:.4g}) across a periodic side",
                       extent[axis], c.domain.length(axis), 2.0 * support));
}

// The keys of a body that only some shapes or motions take.
constexpr std::array<std::string_view, 6> kShapeKeys{"diameter", "semi_axes", "size", "corner_radius",
                                                     "vertices", "length"};
constexpr std::array<std::string_view, 2> kPrescribedKeys{"velocity", "angular_velocity"};
constexpr std::array<std::string_view, 2> kFreeKeys{"initial_velocity", "initial_angular_velocity"};

// A key written for body i that its shape or motion does not take is an error, not silently ignored.
template <int D>
void check_body_keys(const Model<D>& c, std::size_t i, const Origins& origins) {
  const BodySpec<D>& body = c.bodies[i];
  auto reject = [&](std::string_view name, std::string_view what) {
    const std::string key = fmt::format("bodies.{}.{}", i, name);
    if (origins.count(key)) fail(origins, key, fmt::format("{} does not belong to {}", key, what));
  };
  const auto own = shape_keys(body.shape);
  for (std::string_view name : kShapeKeys)
    if (std::find(own.begin(), own.end(), name) == own.end())
      reject(name, fmt::format("shape = \"{}\" (its keys: {})", name_of(BodyGeometry<D>::names, body.shape),
                               fmt::join(own, ", ")));
  if (body.motion != Motion::prescribed)
    for (std::string_view name : kPrescribedKeys) reject(name, "a body whose motion is not \"prescribed\"");
  if (body.motion != Motion::free)
    for (std::string_view name : kFreeKeys) reject(name, "a body whose motion is not \"free\"");
  if (body.no_slip()) {
    reject("viscosity_ratio",
           "a body whose surface is \"no_slip\" (its particles take the fluid's viscosity)");
    const std::string key = fmt::format("bodies.{}.surface", i);
    if (!body.held())
      fail(origins, key,
           fmt::format("{} = \"no_slip\" is for a fixed or prescribed body: a free body's surface is the "
                       "blended band of the paper (surface = \"blended\")",
                       key));
    if (c.numerics.viscous_step != ViscousStep::explicit_euler)
      fail(origins, key,
           fmt::format("{} = \"no_slip\" is not built for numerics.viscous_step = \"implicit\" yet: use the "
                       "explicit step",
                       key));
  }
  std::vector<std::pair<std::string, std::string>> expressions;
  for (const std::string& text : body.velocity) expressions.emplace_back(fmt::format("bodies.{}.velocity", i), text);
  if constexpr (D == 2)
    expressions.emplace_back(fmt::format("bodies.{}.angular_velocity", i), body.angular_velocity);
  else
    for (const std::string& text : body.angular_velocity)
      expressions.emplace_back(fmt::format("bodies.{}.angular_velocity", i), text);
  for (const auto& [key, text] : expressions) {
    try {
      Expression(text, key, {"t"})({0.0});
    } catch (const InputError& e) {
      fail(origins, key, e.what());
    }
  }
}

// The smallest gap between a body and the walls (contact/gap.hpp: exact from the shape's extent); periodic
// sides are none.
double wall_gap(const Model<2>& c, const BodySpec<2>& body, const Shape& shape) {
  double gap = std::numeric_limits<double>::infinity();
  for (SideIndex side : {left_side, right_side, bottom_side, top_side})
    gap = std::min(gap, gap_to_wall({&shape, body.center, body.angle}, side, c.domain).distance);
  return gap;
}

void check_inside_box(const Model<2>& c, std::size_t i, const Shape& shape, const Origins& origins) {
  const BodySpec<2>& body = c.bodies[i];
  const std::string key = fmt::format("bodies.{}.center", i);
  const Vec2 x = body.center;
  if (x.x < 0.0 || x.x > c.domain.width || x.y < 0.0 || x.y > c.domain.height)
    fail(origins, key,
         fmt::format("{} = {}: the centre lies outside the box [0, {}] x [0, {}]", key, show(x),
                     c.domain.width, c.domain.height));
  const double gap = wall_gap(c, body, shape);
  if (gap >= c.dx() * (1.0 - kSlack)) return;
  const std::string what =
      gap < -kSlack
          ? fmt::format("reaches outside the box [0, {}] x [0, {}]", c.domain.width, c.domain.height)
      : gap <= kSlack
          ? std::string("touches a wall")
          : fmt::format("is {:.4g} from a wall, closer than one particle spacing dx = {:.4g}", gap, c.dx());
  fail(origins, key,
       fmt::format("{} = {}: the body ({}) {}", key, show(x), name_of(shape_names, body.shape), what));
}

// Across a periodic side a body meets its own image, one period away (and, with two periodic sides, the
// images along the diagonals): it keeps at least dx from each, as from another body.
void check_clear_of_images(const Model<2>& c, std::size_t i, const Shape& shape, const Origins& origins) {
  const BodySpec<2>& body = c.bodies[i];
  const double w = c.domain.width, h = c.domain.height;
  std::vector<Vec2> shifts;
  if (c.domain.periodic_x()) shifts.push_back({w, 0.0});
  if (c.domain.periodic_y()) shifts.push_back({0.0, h});
  if (c.domain.periodic_x() && c.domain.periodic_y()) shifts.insert(shifts.end(), {{w, h}, {w, -h}});
  for (const Vec2 shift : shifts) {
    if (norm(shift) - 2.0 * shape.bounding_radius() > c.dx()) continue;
    const double gap = gap_between({&shape, body.center, body.angle},
                                   {&shape, body.center + shift, body.angle}, 0.125 * c.dx())
                           .distance;
    if (gap >= c.dx() * (1.0 - kSlack)) continue;
    const std::string key = fmt::format("bodies.{}.{}", i, shape_keys(body.shape).front());
    fail(
        origins, key,
        fmt::format("{}: the body ({}) {} its own periodic image at [{}, {}] from it (the period is {} x {})",
                    key, name_of(shape_names, body.shape),
                    gap <= kSlack ? std::string("overlaps")
                                  : fmt::format("is {:.4g}, less than dx = {:.4g}, from", gap, c.dx()),
                    shift.x, shift.y, w, h));
  }
}

// The gap between two bodies as placed in the case (contact/gap.hpp), b at its image nearest a; bodies whose
// bounding circles are more than dx apart are not looked at closer.
double gap_of(const Model<2>& c, const BodySpec<2>& a, const Shape& sa, const BodySpec<2>& b, const Shape& sb) {
  const Vec2 d = c.domain.separation(b.center, a.center);
  const double far = norm(d) - sa.bounding_radius() - sb.bounding_radius();
  if (far > c.dx()) return far;
  return gap_between({&sa, a.center, a.angle}, {&sb, a.center + d, b.angle}, 0.125 * c.dx()).distance;
}

// In 3D (contact/solid_gap.hpp): the gap to the walls exact, between bodies and to a body's own periodic
// images exact where one is a sphere, else the separating-axis bound, which may refuse two solids a little
// more than dx apart at a slant but never lets an overlap through.
PlacedSolid placed_as_given(const BodySpec<3>& body, const Solid& shape) {
  return {&shape, body.center, initial_orientation(body)};
}

void check_inside_box(const Model<3>& c, std::size_t i, const Solid& shape, const Origins& origins) {
  const BodySpec<3>& body = c.bodies[i];
  const std::string key = fmt::format("bodies.{}.center", i);
  const std::string box = fmt::format("[0, {}] x [0, {}] x [0, {}]", c.domain.width, c.domain.height,
                                      c.domain.depth);
  for (int k = 0; k < 3; ++k)
    if (body.center[k] < 0.0 || body.center[k] > c.domain.length(k))
      fail(origins, key, fmt::format("{} = {}: the centre lies outside the box {}", key, show(body.center), box));
  double gap = std::numeric_limits<double>::infinity();
  for (int side = 0; side < 6; ++side)
    gap = std::min(gap,
                   gap_to_wall(placed_as_given(body, shape), static_cast<SideIndex>(side), c.domain).distance);
  if (gap >= c.dx() * (1.0 - kSlack)) return;
  const std::string what =
      gap < -kSlack   ? fmt::format("reaches outside the box {}", box)
      : gap <= kSlack ? std::string("touches a wall")
                      : fmt::format("is {:.4g} from a wall, closer than one particle spacing dx = {:.4g}", gap, c.dx());
  fail(origins, key,
       fmt::format("{} = {}: the body ({}) {}", key, show(body.center), name_of(solid_names, body.shape), what));
}

void check_clear_of_images(const Model<3>& c, std::size_t i, const Solid& shape, const Origins& origins) {
  const BodySpec<3>& body = c.bodies[i];
  for (int k = 0; k < 3; ++k) {
    if (!c.domain.periodic(k)) continue;
    PlacedSolid image = placed_as_given(body, shape);
    image.centre[k] += c.domain.length(k);
    const double gap = gap_between(placed_as_given(body, shape), image).distance;
    if (gap >= c.dx() * (1.0 - kSlack)) continue;
    const std::string key = fmt::format("bodies.{}.{}", i, shape_keys(body.shape).front());
    fail(origins, key,
         fmt::format("{}: the body ({}) comes within {:.4g} (less than dx = {:.4g}) of its own periodic image "
                     "across the {} axis (the period is {})",
                     key, name_of(solid_names, body.shape), gap, c.dx(), "xyz"[k], c.domain.length(k)));
  }
}

double gap_of(const Model<3>& c, const BodySpec<3>& a, const Solid& sa, const BodySpec<3>& b, const Solid& sb) {
  PlacedSolid image = placed_as_given(b, sb);  // b at its image nearest a
  image.centre = a.center - c.domain.separation(a.center, b.center);
  return gap_between(placed_as_given(a, sa), image).distance;
}

template <int D>
void check_apart(const Model<D>& c, const std::vector<BodyShape<D>>& shapes, std::size_t j, std::size_t i,
                 const Origins& origins) {
  const BodySpec<D>& a = c.bodies[j];
  const BodySpec<D>& b = c.bodies[i];
  const double gap = gap_of(c, a, shapes[j], b, shapes[i]);
  if (gap >= c.dx() * (1.0 - kSlack)) return;
  const std::string key = fmt::format("bodies.{}.center", i);
  const std::string what = gap <= kSlack ? std::string("overlaps")
                                         : fmt::format("is {:.4g}, less than dx = {:.4g}, from", gap, c.dx());
  fail(origins, key,
       fmt::format("{} = {}: the body {} body {} at {}", key, show(b.center), what, j, show(a.center)));
}

template <int D>
void check_bodies(const Model<D>& c, const Origins& origins) {
  std::vector<BodyShape<D>> shapes;
  for (std::size_t i = 0; i < c.bodies.size(); ++i) {
    check_body_keys(c, i, origins);
    try {
      shapes.push_back(shape_of(c.bodies[i], i));
    } catch (const InputError& e) {
      const std::string key = fmt::format("bodies.{}.{}", i, shape_keys(c.bodies[i].shape).front());
      const std::string what = e.what();  // the shape's own messages ("ellipse: ...") do not name the key
      fail(origins, key, what.find(key) == std::string::npos ? fmt::format("{}: {}", key, what) : what);
    }
    check_inside_box(c, i, shapes[i], origins);
    check_clear_of_images(c, i, shapes[i], origins);
    for (std::size_t j = 0; j < i; ++j) check_apart(c, shapes, j, i, origins);
  }
}

// restitution, lubrication and friction shape the spring-dashpot only; written for another model they are
// an error.
template <int D>
void check_contact(const Model<D>& c, const Origins& origins) {
  if (c.contact.model == ContactModel::spring_dashpot) return;
  for (std::string_view name : {"restitution", "lubrication", "friction"}) {
    const std::string key = fmt::format("contact.{}", name);
    if (origins.count(key))
      fail(origins, key,
           fmt::format("{} does not belong to contact.model = \"{}\" (only \"spring_dashpot\" takes it)", key,
                       name_of(contact_model_names, c.contact.model)));
  }
}

template <int D>
void check_initial_flow(const Model<D>& c, const Origins& origins) {
  const Vec<D> centre = make_vec<D>([&](int k) { return 0.5 * c.domain.length(k); });
  for (int k = 0; k < D; ++k) {
    const std::string key = fmt::format("initial.velocity[{}]", k);
    try {
      Expression(c.initial.velocity[k], key, coordinate_names<D>())(centre);
    } catch (const InputError& e) {
      fail(origins, "initial.velocity", e.what());
    }
  }
}

// The paper's crossing is a height inside the box: below 0 or above the top no body can cross it.
template <int D>
void check_output(const Model<D>& c, const Origins& origins) {
  const auto& h = c.output.crossing_height;
  if (h && (*h < 0.0 || *h > c.domain.height))
    fail(origins, "output.crossing_height",
         fmt::format("output.crossing_height = {} is out of range: it must be a height in the box, in [0, {}] "
                     "(domain.height)",
                     *h, c.domain.height));
}

// A 3D case is laid out on the cubic lattice, its bodies carved from it or, "body_fitted", its spheres in
// shells (particles/layout.hpp): the rings, which circle a disk, are refused.
void check_layout(const Model<3>& c, const Origins& origins) {
  if (c.numerics.layout == Layout::rings)
    fail(origins, "numerics.layout",
         "numerics.layout = \"rings\" circles a disk: a 3D case takes \"lattice\" or \"body_fitted\"");
}

}  // namespace

template <int D>
void check_model(const Model<D>& c, const Origins& origins) {
  check_ranges(c, origins);
  check_sides(c, origins);
  if constexpr (D == 3) check_layout(c, origins);
  check_bodies(c, origins);
  check_contact(c, origins);
  check_initial_flow(c, origins);
  check_output(c, origins);
}

template void check_model(const Model<2>&, const Origins&);
template void check_model(const Model<3>&, const Origins&);

}  // namespace isph
