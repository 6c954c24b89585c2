#pragma once
// A body's shape placed in the box, as the layouts see it, and what differs with the dimension in what they
// ask of one: in 2D a Shape at a centre and an angle (PlacedShape, shapes/shape.hpp), in 3D a Solid at a
// centre and an orientation (PlacedSolid). Both give the signed distance of a point and the outward normal
// of the surface nearest it, across the periodic sides of a domain.
#include "isph/bodies/rotation.hpp"
#include "isph/model/boundary.hpp"
#include "isph/shapes/shape.hpp"
#include "isph/shapes/solid.hpp"

namespace isph {

// A solid placed in space: x = centre + R(orientation) s for s in the body frame.
struct PlacedSolid {
  const Solid* solid;
  Vec3 centre;
  Quaternion orientation;

  Vec3 to_body(Vec3 x) const { return isph::to_body(x - centre, orientation); }
  Vec3 to_world(Vec3 s) const { return centre + isph::to_world(s, orientation); }
  double signed_distance(Vec3 x) const { return solid->signed_distance(to_body(x)); }
};

template <int D>
struct PlacedBodyOf;
template <>
struct PlacedBodyOf<2> {
  using type = PlacedShape;
};
template <>
struct PlacedBodyOf<3> {
  using type = PlacedSolid;
};
template <int D>
using PlacedBody = typename PlacedBodyOf<D>::type;

// The signed distance of a point from a body (from its image nearest the point, across periodic sides) and
// the outward unit normal, in the world frame, of the surface point nearest it.
template <int D>
struct SurfaceNear {
  double distance;
  Vec<D> normal;
};
inline SurfaceNear<2> surface_near(const Domain<2>& domain, const PlacedShape& b, Vec2 p) {
  const Shape::Closest c = b.shape->closest(b.to_body(b.centre + domain.separation(p, b.centre)));
  return {c.distance, b.to_world(c.normal) - b.centre};
}
inline SurfaceNear<3> surface_near(const Domain<3>& domain, const PlacedSolid& b, Vec3 p) {
  const Vec3 s = b.to_body(b.centre + domain.separation(p, b.centre));
  return {b.solid->signed_distance(s), to_world(b.solid->normal(s), b.orientation)};
}

// The largest distance of the body's surface from its centre.
inline double bounding_radius(const PlacedShape& b) { return b.shape->bounding_radius(); }
inline double bounding_radius(const PlacedSolid& b) { return b.solid->bounding_radius(); }

}  // namespace isph
