#pragma once
#include "isph/core/vec2.hpp"

namespace isph {

// The rigid state of one body: centre of the solid particles, its velocity U, angle theta and spin omega.
struct BodyState {
  Vec2 centre;
  Vec2 velocity;
  double theta = 0.0;
  double omega = 0.0;
};

}  // namespace isph
