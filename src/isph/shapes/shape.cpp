#include "isph/shapes/shape.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include "isph/core/errors.hpp"

namespace isph {

namespace {

constexpr double pi = std::numbers::pi;

// Pieces of a curve split into ceil(length / spacing) equal parts: the parts a piece needs.
int parts(double length, double spacing) {
  return std::max(1, static_cast<int>(std::ceil(length / spacing - 1e-9)));
}

// Whether segments [a, b] and [c, d] share a point (touching and collinear overlap included).
bool segments_meet(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  auto side = [](Vec2 o, Vec2 p, Vec2 q) { return cross(p - o, q - o); };
  auto within = [](Vec2 o, Vec2 p, Vec2 q) {  // q on the line of o-p: inside their box
    return std::min(o.x, p.x) <= q.x && q.x <= std::max(o.x, p.x) && std::min(o.y, p.y) <= q.y &&
           q.y <= std::max(o.y, p.y);
  };
  const double d1 = side(c, d, a), d2 = side(c, d, b), d3 = side(a, b, c), d4 = side(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  return (d1 == 0 && within(c, d, a)) || (d2 == 0 && within(c, d, b)) || (d3 == 0 && within(a, b, c)) ||
         (d4 == 0 && within(a, b, d));
}

// Polygon moments by the shoelace formulas: area, first moment and polar second moment about the origin.
struct PolygonMoments {
  double area = 0.0;
  Vec2 first;
  double second = 0.0;
};
PolygonMoments polygon_moments(const std::vector<Vec2>& v) {
  PolygonMoments m;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % v.size()];
    const double c = cross(a, b);
    m.area += 0.5 * c;
    m.first += (c / 6.0) * (a + b);
    m.second += (c / 12.0) * (dot(a, a) + dot(a, b) + dot(b, b));
  }
  return m;
}

void check_polygon(const std::vector<Vec2>& v, const std::string& key) {
  const std::size_t n = v.size();
  if (n < 3) throw InputError(fmt::format("{}: a polygon needs at least 3 vertices, got {}", key, n));
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(v[i].x) || !std::isfinite(v[i].y))
      throw InputError(fmt::format("{}: vertex {} is not a finite number", key, i));
    if (norm(v[(i + 1) % n] - v[i]) == 0.0)
      throw InputError(fmt::format("{}: vertices {} and {} coincide", key, i, (i + 1) % n));
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = v[i], b = v[(i + 1) % n], c = v[(i + 2) % n];
    if (cross(b - a, c - b) == 0.0 && dot(b - a, c - b) < 0.0)
      throw InputError(fmt::format("{}: the polygon folds back on itself at vertex {}", key, (i + 1) % n));
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through vertex 0
      if (segments_meet(a, b, v[j], v[(j + 1) % n]))
        throw InputError(fmt::format("{}: the polygon intersects itself (edges {} and {})", key, i, j));
    }
  }
  if (polygon_moments(v).area <= 0.0)
    throw InputError(
        fmt::format("{}: the vertices must be counter-clockwise (the signed area is <= 0)", key));
}

// Arc length along the ellipse (a cos t, b sin t) from 0 to t, by 5-point Gauss-Legendre on a fixed table.
class EllipseArc {
 public:
  EllipseArc(double a, double b) : a_(a), b_(b) {
    table_.resize(intervals + 1, 0.0);
    for (int i = 0; i < intervals; ++i) table_[i + 1] = table_[i] + length(step * i, step * (i + 1));
  }
  double perimeter() const { return table_.back(); }
  // The parameter at arc length s in [0, perimeter].
  double parameter(double s) const {
    const int i =
        std::clamp(static_cast<int>(std::upper_bound(table_.begin(), table_.end(), s) - table_.begin()) - 1,
                   0, intervals - 1);
    const double t0 = step * i;
    double t = t0 + step * (s - table_[i]) / (table_[i + 1] - table_[i]);
    for (int k = 0; k < 4; ++k) t -= (table_[i] + length(t0, t) - s) / speed(t);  // Newton
    return t;
  }

 private:
  static constexpr int intervals = 2048;
  static constexpr double step = 2.0 * pi / intervals;
  double speed(double t) const { return std::hypot(a_ * std::sin(t), b_ * std::cos(t)); }
  double length(double t0, double t1) const {
    static constexpr double x[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                                    0.9061798459386640};
    static constexpr double w[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                    0.2369268850561891, 0.2369268850561891};
    const double mid = 0.5 * (t0 + t1), half = 0.5 * (t1 - t0);
    double sum = 0.0;
    for (int k = 0; k < 5; ++k) sum += w[k] * speed(mid + half * x[k]);
    return half * sum;
  }
  double a_, b_;
  std::vector<double> table_;
};

// The shape itself, once its measures are finite: sizes past about 1e77 (the second moment grows as the
// fourth power of the size) overflow a double, and the outline sampling of the contact gap and the moments
// would then work on inf and NaN.
Shape with_finite_measures(Shape s, const std::string& what) {
  for (double measure : {s.area(), s.second_moment(), s.outline_length(), s.bounding_radius()})
    if (!std::isfinite(measure))
      throw InputError(fmt::format(
          "{}: the shape is too large: its area, second moment or outline length overflows a double", what));
  return s;
}

}  // namespace

Shape Shape::disk(double diameter) {
  if (!(diameter > 0.0) || !std::isfinite(diameter))
    throw InputError(fmt::format("disk: the diameter must be positive, got {}", diameter));
  Shape s;
  s.kind_ = ShapeKind::disk;
  s.semi_axes_ = {0.5 * diameter, 0.5 * diameter};
  return with_finite_measures(std::move(s), "disk");
}

Shape Shape::ellipse(Vec2 semi_axes) {
  if (!(semi_axes.x > 0.0 && semi_axes.y > 0.0) || !std::isfinite(semi_axes.x) || !std::isfinite(semi_axes.y))
    throw InputError(
        fmt::format("ellipse: the semi-axes must be positive, got [{}, {}]", semi_axes.x, semi_axes.y));
  Shape s;
  s.kind_ = ShapeKind::ellipse;
  s.semi_axes_ = semi_axes;
  return with_finite_measures(std::move(s), "ellipse");
}

Shape Shape::rectangle(Vec2 size, double corner_radius) {
  if (!(size.x > 0.0 && size.y > 0.0) || !std::isfinite(size.x) || !std::isfinite(size.y))
    throw InputError(fmt::format("rectangle: the size must be positive, got [{}, {}]", size.x, size.y));
  const double most = 0.5 * std::min(size.x, size.y);
  if (!(corner_radius >= 0.0 && corner_radius <= most * (1.0 + 1e-12)))
    throw InputError(fmt::format("rectangle: corner_radius must be in [0, min(w, h)/2] = [0, {}], got {}",
                                 most, corner_radius));
  Shape s;
  s.kind_ = ShapeKind::rectangle;
  s.semi_axes_ = 0.5 * size;
  s.corner_radius_ = std::min(corner_radius, most);
  return with_finite_measures(std::move(s), "rectangle");
}

Shape Shape::polygon(std::vector<Vec2> vertices, const std::string& key) {
  check_polygon(vertices, key);
  const PolygonMoments m = polygon_moments(vertices);
  Shape s;
  s.kind_ = ShapeKind::polygon;
  s.centroid_offset_ = (1.0 / m.area) * m.first;
  for (auto& v : vertices) v -= s.centroid_offset_;
  s.vertices_ = std::move(vertices);
  const std::size_t n = s.vertices_.size();
  s.vertex_s_.assign(1, 0.0);  // the arc length to each vertex, then the perimeter
  for (std::size_t i = 0; i < n; ++i)
    s.vertex_s_.push_back(s.vertex_s_.back() + norm(s.vertices_[(i + 1) % n] - s.vertices_[i]));
  return with_finite_measures(std::move(s), key);
}

double Shape::area() const {
  const double a = semi_axes_.x, b = semi_axes_.y, r = corner_radius_;
  switch (kind_) {
    case ShapeKind::disk:
    case ShapeKind::ellipse:
      return pi * a * b;
    case ShapeKind::rectangle:
      return 4.0 * a * b - (4.0 - pi) * r * r;
    case ShapeKind::polygon:
      return polygon_moments(vertices_).area;
  }
  return 0.0;
}

double Shape::equivalent_diameter() const {
  if (kind_ == ShapeKind::disk) return 2.0 * semi_axes_.x;  // exactly the diameter it was given
  return std::sqrt(4.0 * area() / pi);
}

double Shape::second_moment() const {
  const double a = semi_axes_.x, b = semi_axes_.y, r = corner_radius_;
  switch (kind_) {
    case ShapeKind::disk:
    case ShapeKind::ellipse:
      return 0.25 * pi * a * b * (a * a + b * b);
    case ShapeKind::rectangle: {
      // The cross of a w x (h - 2r) bar and two (w - 2r) x r caps, and four quarter disks about the inner
      // corners (cx, cy): J about the disk centre pi r^4 / 8, plus 2 c . (first moment) + A |c|^2.
      const double w = 2.0 * a, h = 2.0 * b, cx = a - r, cy = b - r;
      auto bar = [](double bw, double bh, Vec2 at) {
        return bw * bh * ((bw * bw + bh * bh) / 12.0 + norm2(at));
      };
      const double cross_part = bar(w, h - 2.0 * r, {}) + 2.0 * bar(w - 2.0 * r, r, {0.0, b - 0.5 * r});
      const double quarter = pi * r * r * r * r / 8.0 + (2.0 * r * r * r / 3.0) * (cx + cy) +
                             0.25 * pi * r * r * (cx * cx + cy * cy);
      return cross_part + 4.0 * quarter;
    }
    case ShapeKind::polygon:
      return polygon_moments(vertices_).second;
  }
  return 0.0;
}

double Shape::extent(Vec2 n) const {
  switch (kind_) {
    case ShapeKind::disk:
      return semi_axes_.x;
    case ShapeKind::ellipse:
      return std::hypot(semi_axes_.x * n.x, semi_axes_.y * n.y);
    case ShapeKind::rectangle:  // the inner box's corner along n, grown by r
      return (semi_axes_.x - corner_radius_) * std::abs(n.x) +
             (semi_axes_.y - corner_radius_) * std::abs(n.y) + corner_radius_;
    case ShapeKind::polygon: {
      double most = -std::numeric_limits<double>::infinity();
      for (Vec2 v : vertices_) most = std::max(most, dot(v, n));
      return most;
    }
  }
  return 0.0;
}

Vec2 Shape::support(Vec2 n) const {
  constexpr double flat = 1e-12;  // a side within this of facing n exactly counts as facing it
  switch (kind_) {
    case ShapeKind::disk:
      return semi_axes_.x * n;
    case ShapeKind::ellipse: {  // where the gradient (x / a^2, y / b^2) is along n
      const Vec2 an = times(semi_axes_, n);
      return (1.0 / norm(an)) * times(semi_axes_, an);
    }
    case ShapeKind::rectangle: {
      // The inner box's corner toward n (the middle of a side that faces n), grown by r.
      auto toward = [](double c) { return std::abs(c) <= flat ? 0.0 : (c < 0.0 ? -1.0 : 1.0); };
      return times(semi_axes_ - Vec2{corner_radius_, corner_radius_}, {toward(n.x), toward(n.y)}) +
             corner_radius_ * n;
    }
    case ShapeKind::polygon: {  // the farthest vertex; of several (a side facing n), the middle of their span
      const double tie = extent(n) - flat * bounding_radius();
      double first = std::numeric_limits<double>::infinity(), last = -first;
      Vec2 from, to;
      for (Vec2 v : vertices_) {
        if (dot(v, n) < tie) continue;
        const double along = cross(n, v);
        if (along < first) first = along, from = v;
        if (along > last) last = along, to = v;
      }
      return 0.5 * (from + to);
    }
  }
  return {};
}

double Shape::bounding_radius() const {
  switch (kind_) {
    case ShapeKind::disk:
    case ShapeKind::ellipse:
      return std::max(semi_axes_.x, semi_axes_.y);
    case ShapeKind::rectangle:
      return norm(semi_axes_ - Vec2{corner_radius_, corner_radius_}) + corner_radius_;
    case ShapeKind::polygon: {
      double most = 0.0;
      for (const auto& v : vertices_) most = std::max(most, norm(v));
      return most;
    }
  }
  return 0.0;
}

std::vector<Vec2> Shape::outline(double spacing) const {
  std::vector<Vec2> out;
  auto segment = [&](Vec2 from, Vec2 to) {  // from included, to left to the next piece
    const double length = norm(to - from);
    if (length <= 0.0) return;
    const int n = parts(length, spacing);
    for (int k = 0; k < n; ++k) out.push_back(from + (static_cast<double>(k) / n) * (to - from));
  };
  auto arc = [&](Vec2 centre, double radius, double from, double to) {
    if (radius <= 0.0) return;
    const int n = parts(radius * (to - from), spacing);
    for (int k = 0; k < n; ++k) {
      const double t = from + (to - from) * k / n;
      out.push_back(centre + radius * Vec2{std::cos(t), std::sin(t)});
    }
  };
  switch (kind_) {
    case ShapeKind::disk:
      arc({}, semi_axes_.x, 0.0, 2.0 * pi);
      break;
    case ShapeKind::ellipse: {
      const EllipseArc arcs(semi_axes_.x, semi_axes_.y);
      const int n = parts(arcs.perimeter(), spacing);
      for (int k = 0; k < n; ++k) {
        const double t = arcs.parameter(arcs.perimeter() * k / n);
        out.push_back({semi_axes_.x * std::cos(t), semi_axes_.y * std::sin(t)});
      }
      break;
    }
    case ShapeKind::rectangle: {
      const double r = corner_radius_, hw = semi_axes_.x, hh = semi_axes_.y, bx = hw - r, by = hh - r;
      segment({hw, -by}, {hw, by});
      arc({bx, by}, r, 0.0, 0.5 * pi);
      segment({bx, hh}, {-bx, hh});
      arc({-bx, by}, r, 0.5 * pi, pi);
      segment({-hw, by}, {-hw, -by});
      arc({-bx, -by}, r, pi, 1.5 * pi);
      segment({-bx, -hh}, {bx, -hh});
      arc({bx, -by}, r, 1.5 * pi, 2.0 * pi);
      break;
    }
    case ShapeKind::polygon:
      for (std::size_t i = 0; i < vertices_.size(); ++i)
        segment(vertices_[i], vertices_[(i + 1) % vertices_.size()]);
      break;
  }
  return out;
}

Vec2 PlacedShape::to_body(Vec2 x) const { return rotate(x - centre, -angle); }
Vec2 PlacedShape::to_world(Vec2 s) const { return centre + rotate(s, angle); }

}  // namespace isph
