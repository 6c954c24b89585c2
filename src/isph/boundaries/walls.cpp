#include "isph/boundaries/walls.hpp"

namespace isph {

void MirrorBox::add_images(Points& points, double support) const {
  points.clear_images();
  for (std::size_t i = 0; i < points.n_real; ++i) {
    const Vec2 p = points.position[i];
    const auto parent = static_cast<std::int32_t>(i);
    // Mirror across a vertical wall (x = 0 or x = width) and across a horizontal one (y = 0 or y = height).
    const bool near_left = p.x < support, near_right = p.x > width_ - support;
    const bool near_bottom = p.y < support, near_top = p.y > height_ - support;
    const double mx = near_left ? -p.x : 2.0 * width_ - p.x;
    const double my = near_bottom ? -p.y : 2.0 * height_ - p.y;
    const bool side = near_left || near_right, end = near_bottom || near_top;
    if (side) points.add_image(parent, {mx, p.y}, {-1.0, 1.0}, -1.0);   // wall: u' = 2 u_wall - u
    if (end) points.add_image(parent, {p.x, my}, {1.0, -1.0}, -1.0);
    if (side && end) points.add_image(parent, {mx, my}, {-1.0, -1.0}, 1.0);  // corner: u' = +u
  }
}

bool MirrorBox::keep_inside(Vec2& position) const {
  bool moved = false;
  auto fold = [&moved](double& v, double hi) {
    if (v < 0.0) { v = -v; moved = true; }
    if (v > hi) { v = 2.0 * hi - v; moved = true; }
  };
  fold(position.x, width_);
  fold(position.y, height_);
  return moved;
}

bool MirrorBox::inside(Vec2 position, double clearance) const {
  return position.x > clearance && position.x < width_ - clearance && position.y > clearance &&
         position.y < height_ - clearance;
}

}  // namespace isph
