#pragma once
// Level sets {s : phi(s) = c} of a shape's signed distance phi in its own frame: closed curves found by
// marching squares on a grid, made exact by projection along the normal, and points spaced along them.
#include <vector>

#include "isph/shapes/shape.hpp"

namespace isph {

// The signed distance sampled at the nodes (i g, j g), |i|, |j| <= n, of a square grid about the centroid
// that covers the shape's bounding disk grown by `reach`.
class DistanceField {
 public:
  DistanceField(const Shape& shape, double cell, double reach);

  const Shape& shape() const { return *shape_; }
  // Whether phi(-x, y) = phi(x, y) at every node (to 1e-9 of a cell): the shape mirror-symmetric about the
  // axis x = 0 of its frame.
  bool mirror_symmetric() const;
  // The largest depth -phi over the nodes (the centroid is one of them).
  double deepest() const;
  // The nodes where phi < level.
  std::vector<Vec2> nodes_below(double level) const;
  // The closed curves of phi = level with phi < level on their left, as polylines through the grid's edges
  // (closed unless the level reaches past the grid).
  std::vector<std::vector<Vec2>> contours(double level) const;

 private:
  int nodes() const { return 2 * n_ + 1; }
  Vec2 node(int i, int j) const { return {(i - n_) * cell_, (j - n_) * cell_}; }
  double value(int i, int j) const { return phi_[static_cast<std::size_t>(j) * nodes() + i]; }

  const Shape* shape_;
  double cell_;
  int n_;
  std::vector<double> phi_;
};

// The point of phi = level reached from p along the normal (two Newton steps; exact where the nearest
// outline point stays the same).
Vec2 project_to_level(const Shape& shape, double level, Vec2 p);

// Points along one closed curve of phi = level (a contour of a DistanceField): a point at each corner of the
// curve, and each piece between corners (the whole curve where it has none) divided into equal arcs as near
// `spacing` as a whole number of them allows; a curve without corners from where it crosses x = 0 highest.
std::vector<Vec2> sample_contour(const Shape& shape, double level, const std::vector<Vec2>& contour,
                                 double spacing);

}  // namespace isph
