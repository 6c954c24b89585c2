#pragma once
// A body's shape where it stands, as contact and the layouts see it: in 2D a Shape at a centre and an angle
// (PlacedShape, shape.hpp), in 3D a Solid at a centre and an orientation (PlacedSolid); Placed<D> names the
// one of dimension D.
#include "isph/bodies/rotation.hpp"
#include "isph/shapes/shape.hpp"
#include "isph/shapes/solid.hpp"

namespace isph {

// A solid placed in space: x = centre + R(orientation) s for s in the body frame.
struct PlacedSolid {
  const Solid* shape;
  Vec3 centre;
  Quaternion orientation;

  Vec3 to_body(Vec3 x) const { return isph::to_body(x - centre, orientation); }
  Vec3 to_world(Vec3 s) const { return centre + isph::to_world(s, orientation); }
  double signed_distance(Vec3 x) const { return shape->signed_distance(to_body(x)); }
  // The support function in the world frame: the largest (x - centre) . n over the placed solid.
  double extent(Vec3 n) const { return shape->extent(isph::to_body(n, orientation)); }
  // The support point in the world frame: the farthest point along n (Solid::support).
  Vec3 support(Vec3 n) const {
    return centre + isph::to_world(shape->support(isph::to_body(n, orientation)), orientation);
  }
};

template <int D>
struct PlacedGeometry;
template <>
struct PlacedGeometry<2> {
  using Type = PlacedShape;
};
template <>
struct PlacedGeometry<3> {
  using Type = PlacedSolid;
};
template <int D>
using Placed = typename PlacedGeometry<D>::Type;

}  // namespace isph
