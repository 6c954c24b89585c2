#pragma once
// Particle packing for an initial layout: the free points moved down the gradient of the spread of the number
// density about the square (cubic) lattice's (the packing of Colagrossi et al. 2012, with a background
// pressure as in the shifting of Lind et al. 2012), the other points held, walls mirrored and periodic sides
// wrapped. Written once for D = 2 and 3; the bodies are Placed<D> (shapes/placed_solid.hpp).
#include <functional>
#include <vector>

#include "isph/model/boundary.hpp"
#include "isph/particles/placed_body.hpp"

namespace isph {

struct Packing {
  double dx;
  double h;  // of the quintic kernel that measures the number density
  int iterations = 300;
  double gain = 1.5;             // of the step, in units of h^2 / psi_0 (unstable from about 3)
  double fluid_clearance = 0.0;  // a free fluid point stays this far outside every body
  double parting = 0.0;  // in dx: a free point also steps half the shortfall away from a point closer (0: none)
};

// Where a point of a layout may go: nowhere (held), in the fluid, or (region = b >= 0) in body b at least
// `depth` inside its surface.
inline constexpr int held_point = -2, fluid_point = -1;
template <int D>
struct PackedPoint {
  Vec<D> at;
  int region = held_point;
  double depth = 0.0;
};

// Move the points that are not held; the held ones only push. Free points stay dx/2 from every wall and
// inside [0, L) along periodic axes. `progress`, where given, hears the share of the iterations done.
template <int D>
void pack(const Domain<D>& domain, const std::vector<Placed<D>>& bodies, const Packing& packing,
          std::vector<PackedPoint<D>>& points, const std::function<void(double)>& progress = {});

}  // namespace isph
