#pragma once
// A rigid body as the model states it: its shape and where it starts, its density and viscosity ratios, and
// how it moves (free, held, or driven by expressions in t). The same keys in 2D and 3D where they mean the
// same; what differs with D is the shape (a Shape in the plane, a Solid in space), the orientation (an
// angle; an axis and an angle) and the spin (one component; three).
#include <array>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "isph/bodies/rotation.hpp"
#include "isph/core/variants.hpp"
#include "isph/core/vec.hpp"
#include "isph/shapes/shape.hpp"
#include "isph/shapes/solid.hpp"

namespace isph {

inline constexpr std::array<Named<ShapeKind>, 4> shape_names{{
    {"disk", ShapeKind::disk, "circular disk: diameter"},
    {"ellipse", ShapeKind::ellipse, "ellipse: semi_axes = [a, b], a along the body's x"},
    {"rectangle", ShapeKind::rectangle, "rectangle: size = [w, h], corner_radius"},
    {"polygon", ShapeKind::polygon, "polygon: vertices = [[x, y], ...] counter-clockwise, body frame"},
}};
inline constexpr std::array<Named<SolidKind>, 4> solid_names{{
    {"sphere", SolidKind::sphere, "sphere: diameter"},
    {"ellipsoid", SolidKind::ellipsoid, "ellipsoid: semi_axes = [a, b, c] along the body's x, y, z"},
    {"box", SolidKind::box, "box: size = [w, h, l] along the body's x, y, z, corner_radius"},
    {"cylinder", SolidKind::cylinder, "circular cylinder: diameter, length along the body's z"},
}};

// The geometry of a body in D dimensions: its shape type, the kinds and their names.
template <int D>
struct BodyGeometry;
template <>
struct BodyGeometry<2> {
  using ShapeType = Shape;
  using Kind = ShapeKind;
  static constexpr const auto& names = shape_names;
};
template <>
struct BodyGeometry<3> {
  using ShapeType = Solid;
  using Kind = SolidKind;
  static constexpr const auto& names = solid_names;
};
template <int D>
using BodyShape = typename BodyGeometry<D>::ShapeType;

enum class Motion { free, fixed, prescribed };
inline constexpr std::array<Named<Motion>, 3> motion_names{{
    {"free", Motion::free, "moves under the fluid's forces and gravity"},
    {"fixed", Motion::fixed, "held in place"},
    {"prescribed", Motion::prescribed, "velocity and angular_velocity are expressions in t"},
}};

// How the fluid meets a body. The paper's solid is a second fluid of viscosity M, its properties blended
// across the outline by the colour function (Eq. 6-8). A held body may instead be a no-slip surface: its
// particles take the fluid's viscosity and carry, into the viscous term, the fluid's velocity extrapolated
// through the outline (boundaries/body_surface.hpp; docs/decisions.md, "A no-slip surface for held bodies").
enum class BodySurface { blended, no_slip };
inline constexpr std::array<Named<BodySurface>, 2> surface_names{{
    {"blended", BodySurface::blended,
     "a second fluid of viscosity M, blended across the outline (the paper's)"},
    {"no_slip", BodySurface::no_slip,
     "fixed or prescribed bodies: the fluid's velocity extrapolated through the outline, no viscous band"},
}};

// The prescribed spin's expressions: omega(t) in 2D, [wx(t), wy(t), wz(t)] in 3D.
template <int D>
using SpinExpressions = std::conditional_t<D == 2, std::string, std::array<std::string, 3>>;

template <int D>
struct BodySpec {
  typename BodyGeometry<D>::Kind shape{};  // disk; sphere
  double diameter = 1.0;                   // disk, sphere, cylinder
  Vec<D> semi_axes = make_vec<D>([](int k) { return k == 0 ? 0.5 : 0.25; });  // ellipse, ellipsoid
  Vec<D> size = make_vec<D>([](int k) { return k == 0 ? 1.0 : 0.5; });        // rectangle, box
  double corner_radius = 0.0;                                                 // rectangle, box
  std::vector<Vec2> vertices;  // polygon (2D), counter-clockwise, in the body frame
  double length = 1.0;         // cylinder (3D), along the body's z
  Vec<D> center = make_vec<D>([](int k) { return D == 2 ? (k == 0 ? 4.0 : 16.0) : 0.5; });  // centroid, at t = 0
  double angle = 0.0;                                  // 2D: radians, counter-clockwise, initially
  std::array<double, 4> orientation{0.0, 0.0, 1.0, 0.0};  // 3D: [axis x, y, z, angle in rad], initially
  double density_ratio = 1.25;   // R = rho_s / rho_f
  double viscosity_ratio = 100;  // M = mu_s / mu_f
  BodySurface surface = BodySurface::blended;
  Motion motion = Motion::free;
  std::array<std::string, D> velocity = make_names<D>();  // prescribed: U(t)
  SpinExpressions<D> angular_velocity = spin_names();     // prescribed: omega(t)
  Vec<D> initial_velocity;                                // free
  Spin<D> initial_angular_velocity{};                     // free

  bool held() const { return motion != Motion::free; }  // its velocity is given, not computed
  bool no_slip() const { return surface == BodySurface::no_slip; }
  // The viscosity its particles take in the blending (Eq. 7-8): M, or the fluid's at a no-slip surface.
  double blended_viscosity_ratio() const { return no_slip() ? 1.0 : viscosity_ratio; }

 private:
  template <int N>
  static std::array<std::string, N> make_names() {
    std::array<std::string, N> zeros;
    zeros.fill("0");
    return zeros;
  }
  static SpinExpressions<D> spin_names() {
    if constexpr (D == 2)
      return "0";
    else
      return make_names<3>();
  }
};

// The orientation the body starts at: its angle; the rotation about the (normalised) axis by the angle.
inline double initial_orientation(const BodySpec<2>& body) { return body.angle; }
Quaternion initial_orientation(const BodySpec<3>& body);

// The shape the keys of `body` describe (checked; errors name bodies.<index>.<key>).
Shape shape_of(const BodySpec<2>& body, std::size_t index);
Solid shape_of(const BodySpec<3>& body, std::size_t index);

// The keys that belong to each shape beyond those every body has (for the case checks and --help).
std::vector<std::string_view> shape_keys(ShapeKind kind);
std::vector<std::string_view> shape_keys(SolidKind kind);

}  // namespace isph
