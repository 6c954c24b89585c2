#pragma once
// The gaps of convex solids in 3D (docs/decisions.md "Bodies in three dimensions"), from their signed
// distances and support functions (shapes/solid.hpp), as Gap<3>: the signed distance between the surfaces
// (negative where they overlap), the contact point midway between them and the unit normal from b towards a.
// - To a wall of the box: exact, from the support function.
// - Two spheres: exact, from the centres. A sphere and any solid: exact, from the solid's signed distance
//   of the sphere's centre, less the radius (as a disk against any shape in 2D).
// - Any other pair: the separating-axis bound, max over trial axes n of n . d - h_a(n) - h_b(-n) with d the
//   separation of the centres and h the support functions, over the line of centres and the three axes of
//   each body. It never exceeds the true gap (in overlap: its depth is at least the true depth) and equals it
//   for solids that face each other across a face normal of one of them (boxes side by side); across an
//   edge or a slanted face it is low, by up to the largest departure of the solids from their bounding
//   boxes along the axes tried. The normal is that of the best axis; the point midway between the two
//   support points along it (the middles of faces that face each other).
#include "isph/contact/gap.hpp"
#include "isph/model/boundary.hpp"
#include "isph/shapes/placed_solid.hpp"

namespace isph {

// The gap to the wall on `side`: point = the solid's support point toward the wall projected halfway to it,
// normal = the wall's inward normal. A periodic side is no wall: the default Gap<3> (an infinite distance).
Gap<3> gap_to_wall(const PlacedSolid& a, SideIndex side, const Domain<3>& domain);
// The gap between a and b as placed: across a periodic side the caller places b at its image nearest a.
Gap<3> gap_between(const PlacedSolid& a, const PlacedSolid& b);

}  // namespace isph
