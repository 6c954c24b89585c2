#pragma once
// The body-fitted 3D layout of solids other than spheres (spheres take their shells, sphere_shells.hpp): the
// cubic lattice, each body's solid the lattice points inside it recounted to volume / dx^3, and the points within about a kernel support of a
// surface packed (packing.hpp) until psi is even, the solid ones kept dx/2 inside their body, the fluid ones
// dx/2 outside every body; the deeper solid and the farther fluid held.
#include <functional>
#include <vector>

#include "isph/model/boundary.hpp"
#include "isph/particles/placed_body.hpp"

namespace isph {

// The cubic lattice `lattice` made body-fitted to `bodies` (none: the lattice as it is): no two points closer
// than 0.75 dx, every one dx/2 from the walls and inside [0, L) along periodic axes, body b's solid (the
// points inside it) round(volume / dx^3) points where the packing keeps them all. `support` is the quintic
// kernel's that measures psi; `progress`, where given, hears the share of the work done now and then.
std::vector<Vec3> pack_about_solids(const Domain<3>& domain, double dx, double support,
                                    const std::vector<PlacedSolid>& bodies, const std::vector<Vec3>& lattice,
                                    const std::function<void(double)>& progress = {});

}  // namespace isph
