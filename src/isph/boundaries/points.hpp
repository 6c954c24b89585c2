#pragma once
// The points every sum runs over: the real particles 0..n_real-1 followed by wall images. An image
// stands for its parent particle seen through a wall: it sits at the mirrored position, its vector
// fields are multiplied by velocity_sign (u' = S u) and its tensors follow G' = S G R with
// R = diag(reflect.x, reflect.y) (notes §4, §7). For a real particle parent = itself, S = 1, R = I.
#include <cstdint>
#include <vector>

#include "isph/core/vec2.hpp"

namespace isph {

struct Points {
  std::size_t n_real = 0;
  std::vector<Vec2> position;
  std::vector<std::int32_t> parent;
  std::vector<Vec2> reflect;
  std::vector<double> velocity_sign;

  std::size_t size() const { return position.size(); }
  std::size_t n_images() const { return size() - n_real; }

  void clear_images() {
    position.resize(n_real);
    parent.resize(n_real);
    reflect.resize(n_real);
    velocity_sign.resize(n_real);
  }
  void add_image(std::int32_t of, Vec2 at, Vec2 r, double s) {
    position.push_back(at);
    parent.push_back(of);
    reflect.push_back(r);
    velocity_sign.push_back(s);
  }
  // The value a vector field takes at point j: S_j u_parent.
  Vec2 vector_at(const std::vector<Vec2>& field, std::size_t j) const {
    return velocity_sign[j] * field[parent[j]];
  }
  // The velocity gradient at point j, G' = S G R.
  Mat2 gradient_at(const std::vector<Mat2>& field, std::size_t j) const {
    const Mat2& g = field[parent[j]];
    const Vec2 r = reflect[j];
    const double s = velocity_sign[j];
    return {s * g.xx * r.x, s * g.xy * r.y, s * g.yx * r.x, s * g.yy * r.y};
  }
};

}  // namespace isph
