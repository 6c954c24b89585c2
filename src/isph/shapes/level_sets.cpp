#include "isph/shapes/level_sets.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <unordered_map>

namespace isph {

namespace {

// Normals further apart than this across a segment of a contour: refine it (or, when it has shrunk to
// nothing, call its end a corner).
const double corner_cosine = std::cos(20.0 * std::numbers::pi / 180.0);

// A contour as refined: its vertices and which of them are corners.
struct Refined {
  std::vector<Vec2> vertex;
  std::vector<bool> corner;
};

// Between a and b (both on the level), midpoints projected onto the level until the normals agree; a
// segment that shrinks below `tiny` with normals still apart holds a corner (marked at a).
void refine(const Shape& shape, double level, Vec2 a, Vec2 b, double tiny, int depth, Refined& out) {
  const double length = norm(b - a);
  if (dot(shape.normal(a), shape.normal(b)) >= corner_cosine) return;
  if (length < tiny || depth == 0) {
    out.corner.back() = true;
    return;
  }
  const Vec2 mid = 0.5 * (a + b), m = project_to_level(shape, level, mid);
  if (norm(m - mid) > length) return;  // the projection left for another branch: leave the chord as it is
  refine(shape, level, a, m, tiny, depth - 1, out);
  out.vertex.push_back(m);
  out.corner.push_back(false);
  refine(shape, level, m, b, tiny, depth - 1, out);
}

// The polyline v[first], v[first + 1], ... (indices modulo the size) over `steps` of its segments.
struct Piece {
  std::size_t first, steps;
};

double arc_length(const std::vector<Vec2>& v, Piece piece) {
  double length = 0.0;
  for (std::size_t k = 0; k < piece.steps; ++k)
    length += norm(v[(piece.first + k + 1) % v.size()] - v[(piece.first + k) % v.size()]);
  return length;
}

// `count` points at equal arcs along a piece, its first point first.
void divide(const std::vector<Vec2>& v, Piece piece, int count, std::vector<Vec2>& out) {
  const double length = arc_length(v, piece);
  std::size_t k = 0;
  double walked = 0.0;  // arc length at the start of segment k
  auto at = [&](std::size_t s) { return v[(piece.first + s) % v.size()]; };
  for (int m = 0; m < count; ++m) {
    const double target = length * m / count;
    while (k + 1 < piece.steps && walked + norm(at(k + 1) - at(k)) < target) {
      walked += norm(at(k + 1) - at(k));
      ++k;
    }
    const Vec2 a = at(k), b = at(k + 1);
    const double segment = norm(b - a);
    out.push_back(segment > 0.0 ? a + (std::min(target - walked, segment) / segment) * (b - a) : a);
  }
}

}  // namespace

DistanceField::DistanceField(const Shape& shape, double cell, double reach)
    : shape_(&shape),
      cell_(cell),
      n_(static_cast<int>(std::ceil((shape.bounding_radius() + reach) / cell)) + 1) {
  phi_.resize(static_cast<std::size_t>(nodes()) * nodes());
  for (int j = 0; j < nodes(); ++j)
    for (int i = 0; i < nodes(); ++i)
      phi_[static_cast<std::size_t>(j) * nodes() + i] = shape.signed_distance(node(i, j));
}

bool DistanceField::mirror_symmetric() const {
  const double tolerance = 1e-9 * cell_;
  for (int j = 0; j < nodes(); ++j)
    for (int i = 0; i < n_; ++i)
      if (std::abs(value(i, j) - value(nodes() - 1 - i, j)) > tolerance) return false;
  return true;
}

double DistanceField::deepest() const { return -*std::min_element(phi_.begin(), phi_.end()); }

std::vector<Vec2> DistanceField::nodes_below(double level) const {
  std::vector<Vec2> out;
  for (int j = 0; j < nodes(); ++j)
    for (int i = 0; i < nodes(); ++i)
      if (value(i, j) < level) out.push_back(node(i, j));
  return out;
}

std::vector<std::vector<Vec2>> DistanceField::contours(double level) const {
  const int m = nodes();
  // Edge ids: 2 (j m + i) for the edge from node (i, j) along x, + 1 for the one along y.
  auto edge_point = [&](std::int64_t id) {
    const int i = static_cast<int>((id / 2) % m), j = static_cast<int>((id / 2) / m);
    const int i1 = id % 2 == 0 ? i + 1 : i, j1 = id % 2 == 0 ? j : j + 1;
    const double fa = value(i, j) - level, fb = value(i1, j1) - level;
    return node(i, j) + (fa / (fa - fb)) * (node(i1, j1) - node(i, j));
  };
  std::unordered_map<std::int64_t, std::int64_t> next;  // a segment from one edge to the next
  for (int j = 0; j + 1 < m; ++j)
    for (int i = 0; i + 1 < m; ++i) {
      // Corners counter-clockwise and the cell's sides between them, each walked from corner k to k + 1.
      const std::array<double, 4> f{value(i, j) - level, value(i + 1, j) - level, value(i + 1, j + 1) - level,
                                    value(i, j + 1) - level};
      const std::array<std::int64_t, 4> side{
          2 * (std::int64_t{j} * m + i), 2 * (std::int64_t{j} * m + i + 1) + 1,
          2 * (std::int64_t{j + 1} * m + i), 2 * (std::int64_t{j} * m + i) + 1};
      std::array<int, 4> crossed{};
      std::array<bool, 4> leaving{};  // from inside (phi < level) to outside along the walk
      int count = 0;
      for (int k = 0; k < 4; ++k) {
        const bool in_a = f[k] < 0.0, in_b = f[(k + 1) % 4] < 0.0;
        if (in_a == in_b) continue;
        crossed[count] = k;
        leaving[count++] = in_a;
      }
      if (count == 0) continue;
      // Each leaving crossing joins the next entering one (the inside kept together) or, in a saddle whose
      // centre is outside, the previous one.
      const bool centre_inside = f[0] + f[1] + f[2] + f[3] < 0.0;
      for (int c = 0; c < count; ++c) {
        if (!leaving[c]) continue;
        const int to = count == 4 && !centre_inside ? (c + 3) % 4 : (c + 1) % count;
        next[side[crossed[c]]] = side[crossed[to]];
      }
    }
  std::vector<std::vector<Vec2>> out;
  while (!next.empty()) {
    const std::int64_t start = next.begin()->first;
    std::vector<Vec2> curve;
    std::int64_t at = start;
    bool closed = false;
    while (true) {
      const auto it = next.find(at);
      if (it == next.end()) break;
      const Vec2 p = edge_point(at);
      if (curve.empty() || norm(p - curve.back()) > 1e-12 * cell_) curve.push_back(p);
      at = it->second;
      next.erase(it);
      if (at == start) {
        closed = true;
        break;
      }
    }
    if (closed && curve.size() >= 3) out.push_back(std::move(curve));
  }
  return out;
}

Vec2 project_to_level(const Shape& shape, double level, Vec2 p) {
  for (int k = 0; k < 2; ++k) {
    const Shape::Closest c = shape.closest(p);
    p -= (c.distance - level) * c.normal;
  }
  return p;
}

std::vector<Vec2> sample_contour(const Shape& shape, double level, const std::vector<Vec2>& contour,
                                 double spacing) {
  // The traced vertices onto the level (where the projection stays near), then refined about the corners.
  std::vector<Vec2> traced;
  for (const Vec2 p : contour) {
    const Vec2 q = project_to_level(shape, level, p);
    traced.push_back(norm(q - p) < spacing ? q : p);
  }
  Refined refined;
  const std::size_t n = traced.size();
  for (std::size_t k = 0; k < n; ++k) {
    refined.vertex.push_back(traced[k]);
    refined.corner.push_back(false);
    refine(shape, level, traced[k], traced[(k + 1) % n], 1e-9 * spacing, 48, refined);
  }
  const std::vector<Vec2>& v = refined.vertex;
  std::vector<std::size_t> corners;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (refined.corner[k]) corners.push_back(k);
  auto parts = [&](double length) { return std::max(1, static_cast<int>(std::lround(length / spacing))); };
  std::vector<Vec2> out;
  if (corners.empty()) {
    // No corner: start where the curve crosses the axis x = 0 highest (a vertex: the grid has nodes on the
    // axis; angle pi/2 on a circle about the centroid), so that the points of a shape mirror-symmetric about
    // that axis are too; a curve that does not cross it, at its highest point.
    const double on_axis = 1e-9 * spacing;
    auto lower = [on_axis](Vec2 a, Vec2 b) {
      const bool a_on = std::abs(a.x) <= on_axis, b_on = std::abs(b.x) <= on_axis;
      return a_on != b_on ? b_on : a.y < b.y;
    };
    const Piece all{static_cast<std::size_t>(std::max_element(v.begin(), v.end(), lower) - v.begin()),
                    v.size()};
    divide(v, all, parts(arc_length(v, all)), out);
  } else {
    for (std::size_t c = 0; c < corners.size(); ++c) {
      const std::size_t first = corners[c], last = corners[(c + 1) % corners.size()];
      const Piece piece{first, last > first ? last - first : last + v.size() - first};
      divide(v, piece, parts(arc_length(v, piece)), out);
    }
  }
  for (auto& p : out) p = project_to_level(shape, level, p);
  return out;
}

}  // namespace isph
