#pragma once
// The particle layers of one body in its own frame: points on the level sets of its signed distance phi,
// phi = -(m - 1/2) dx inside and phi = (m - 1/2) dx outside, and the core that the inner level sets leave.
#include <vector>

#include "isph/shapes/shape.hpp"

namespace isph {

// A solid point that the packing may move, and how deep inside the body it must stay.
struct DeepPoint {
  Vec2 at;
  double depth;
};

struct BodyLayers {
  std::vector<Vec2> held;                // phi = -dx/2: the layer the outline lies on
  std::vector<DeepPoint> deep;           // on the deeper level sets, then the core to the body's area
  std::vector<std::vector<Vec2>> outer;  // outer[m - 1]: phi = (m - 1/2) dx
};

// The layers of a shape: `outer_count` outer level sets; inside, the level sets while the shape is dx/2
// deeper still behind them and as many core points as the area asks for (area / dx^2 in all). No two points
// of one level set closer than 0.75 dx, nor two solid points; where a level set folds back on itself
// closer than that (a thin part), none of its points there. A shape mirror-symmetric about its axis x = 0
// gets layers that are too, and a core that is too where such a core reaches the area.
BodyLayers body_layers(const Shape& shape, double dx, int outer_count);

}  // namespace isph
