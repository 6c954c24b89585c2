#pragma once
// What the layouts ask of a placed body (Placed<D>, shapes/placed_solid.hpp), where it differs with the
// dimension: the signed distance of a point and the outward normal of the surface nearest it, across the
// periodic sides of a domain.
#include "isph/model/boundary.hpp"
#include "isph/shapes/placed_solid.hpp"

namespace isph {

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
  return {b.shape->signed_distance(s), to_world(b.shape->normal(s), b.orientation)};
}

}  // namespace isph
