// Shapes (src/isph/shapes): signed distance against closed forms for every kind, area, centroid and second
// moment, the normal against the gradient, the outline's spacing and orientation, the support point, the
// outline as a curve, and the polygon's checks.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "isph/core/errors.hpp"
#include "isph/shapes/shape.hpp"

namespace isph {
namespace {

constexpr double pi = std::numbers::pi;

double shoelace(const std::vector<Vec2>& v) {
  double a = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) a += 0.5 * cross(v[i], v[(i + 1) % v.size()]);
  return a;
}

// The L of two bars: [0, 1] x [0, 0.4] and [0, 0.4] x [0.4, 1].
std::vector<Vec2> l_vertices() { return {{0, 0}, {1, 0}, {1, 0.4}, {0.4, 0.4}, {0.4, 1}, {0, 1}}; }

std::vector<Shape> all_kinds() {
  return {Shape::disk(1.0),
          Shape::ellipse({0.5, 0.25}),
          Shape::ellipse({0.2, 0.6}),
          Shape::rectangle({1.0, 0.6}, 0.15),
          Shape::rectangle({0.8, 0.8}, 0.0),
          Shape::polygon(l_vertices())};
}

TEST(Shape, DiskSignedDistanceIsExact) {
  const Shape s = Shape::disk(2.0);
  for (const Vec2 p : {Vec2{0, 0}, Vec2{0.3, -0.2}, Vec2{1, 0}, Vec2{-2, 3}, Vec2{0.6, 0.8}})
    EXPECT_DOUBLE_EQ(s.signed_distance(p), norm(p) - 1.0);
  EXPECT_DOUBLE_EQ(s.area(), pi);
  EXPECT_DOUBLE_EQ(s.second_moment(), 0.5 * pi);
  EXPECT_DOUBLE_EQ(s.bounding_radius(), 1.0);
}

TEST(Shape, EllipseSignedDistanceOnTheAxes) {
  const double a = 0.5, b = 0.25;
  for (const bool tall : {false, true}) {  // the major axis along x, then along y
    const Shape s = tall ? Shape::ellipse({b, a}) : Shape::ellipse({a, b});
    auto at = [&](double major, double minor) { return tall ? Vec2{minor, major} : Vec2{major, minor}; };
    for (double x : {0.5, 0.7, 2.0}) EXPECT_NEAR(s.signed_distance(at(x, 0)), x - a, 1e-14);
    for (double y : {-0.25, 0.3, -1.0, 0.1, 0.0})
      EXPECT_NEAR(s.signed_distance(at(0, y)), std::abs(y) - b, 1e-14);
    // Inside on the major axis: past the centre of curvature the vertex is nearest, before it a point off
    // the axis at distance b sqrt(1 - x^2 / (a^2 - b^2)).
    const double evolute = a - b * b / a;
    for (double x : {0.0, 0.1, -0.3, 0.37})
      EXPECT_NEAR(s.signed_distance(at(x, 0)), -b * std::sqrt(1.0 - x * x / (a * a - b * b)), 1e-13) << x;
    for (double x : {evolute + 0.01, 0.45, -0.49})
      EXPECT_NEAR(s.signed_distance(at(x, 0)), std::abs(x) - a, 1e-14);
    // Just off the centre (where a bisection on s rather than s + 1 loses the digits of the nearest point).
    for (const Vec2 p : {Vec2{1e-10, 2e-13}, Vec2{-3e-9, -1e-12}, Vec2{5e-11, 1e-15}})
      EXPECT_NEAR(s.signed_distance(at(p.x, p.y)), -b + std::abs(p.y), 1e-15);
  }
}

TEST(Shape, EllipseSignedDistanceAlongTheNormals) {
  const double a = 0.5, b = 0.25;
  const Shape s = Shape::ellipse({a, b});
  const double curvature_radius = b * b / a;  // the smallest, at the ends of the major axis
  for (int k = 0; k < 97; ++k) {
    const double t = 2.0 * pi * k / 97 + 0.01;
    const Vec2 q{a * std::cos(t), b * std::sin(t)};
    const Vec2 n = (1.0 / std::hypot(q.x / (a * a), q.y / (b * b))) * Vec2{q.x / (a * a), q.y / (b * b)};
    EXPECT_NEAR(norm(s.normal(q) - n), 0.0, 1e-12);
    for (double d : {-0.9 * curvature_radius, -1e-3, 1e-9, 0.01, 0.3, 3.0}) {
      EXPECT_NEAR(s.signed_distance(q + d * n), d, 1e-12 * std::max(1.0, std::abs(d)));
      EXPECT_NEAR(norm(s.closest(q + d * n).point - q), 0.0, 1e-11);
    }
  }
}

TEST(Shape, RectangleSignedDistanceClosedForms) {
  const Shape box = Shape::rectangle({1.0, 0.6}, 0.0);
  EXPECT_DOUBLE_EQ(box.signed_distance({0, 0}), -0.3);
  EXPECT_DOUBLE_EQ(box.signed_distance({0.4, 0.1}), -0.1);
  EXPECT_DOUBLE_EQ(box.signed_distance({0.8, 0.1}), 0.3);
  EXPECT_DOUBLE_EQ(box.signed_distance({0.8, -0.7}), 0.5);  // past the corner (0.5, -0.3): (0.3, 0.4)
  EXPECT_DOUBLE_EQ(box.signed_distance({0.5, 0.3}), 0.0);
  const double r = 0.15;
  const Shape rounded = Shape::rectangle({1.0, 0.6}, r);
  EXPECT_DOUBLE_EQ(rounded.signed_distance({0, 0}), -0.3);
  EXPECT_DOUBLE_EQ(rounded.signed_distance({0.2, 0.35}), 0.05);
  // About the corner's centre (0.35, 0.15): a circle of radius r.
  for (double t : {0.1, 0.5, 1.2})
    for (double rho : {0.0, 0.05, 0.15, 0.4}) {
      const Vec2 p = Vec2{0.35, 0.15} + rho * Vec2{std::cos(t), std::sin(t)};
      EXPECT_NEAR(rounded.signed_distance(p), rho > 0.0 ? rho - r : -r, 1e-15);
      EXPECT_NEAR(rounded.signed_distance({-p.x, -p.y}), rho > 0.0 ? rho - r : -r, 1e-15);
    }
}

TEST(Shape, PolygonSignedDistanceClosedForms) {
  // A square polygon is the sharp rectangle.
  const Shape square = Shape::polygon({{-0.5, -0.3}, {0.5, -0.3}, {0.5, 0.3}, {-0.5, 0.3}});
  const Shape box = Shape::rectangle({1.0, 0.6}, 0.0);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 500; ++k) {
    const Vec2 p{u(rng), u(rng)};
    EXPECT_NEAR(square.signed_distance(p), box.signed_distance(p), 1e-15);
  }
  // The L, about its centroid.
  const Shape l = Shape::polygon(l_vertices());
  const Vec2 c = l.centroid_offset();
  auto at = [&](double x, double y) { return l.signed_distance(Vec2{x, y} - c); };
  EXPECT_NEAR(at(0.2, 0.2), -0.2, 1e-15);
  EXPECT_NEAR(at(0.7, 0.3), -0.1, 1e-15);
  EXPECT_NEAR(at(0.2, 0.9), -0.1, 1e-15);
  EXPECT_NEAR(at(0.7, 0.6), 0.2, 1e-15);  // in the notch: nearer the lower arm
  EXPECT_NEAR(at(0.5, 0.45), 0.05, 1e-15);
  EXPECT_NEAR(at(1.3, 1.4), std::hypot(0.9, 0.4), 1e-15);  // nearest the vertex (0.4, 1)
  EXPECT_NEAR(at(-0.1, 0.5), 0.1, 1e-15);
  EXPECT_NEAR(at(0.35, 0.35), -std::hypot(0.05, 0.05), 1e-15);  // nearest the reflex vertex (0.4, 0.4)
}

TEST(Shape, AreaCentroidAndSecondMomentClosedForms) {
  const Shape e = Shape::ellipse({0.5, 0.25});
  EXPECT_DOUBLE_EQ(e.area(), pi * 0.125);
  EXPECT_DOUBLE_EQ(e.second_moment(), pi * 0.125 * (0.25 + 0.0625) / 4.0);
  const Shape box = Shape::rectangle({1.0, 0.6}, 0.0);
  EXPECT_DOUBLE_EQ(box.area(), 0.6);
  EXPECT_NEAR(box.second_moment(), 0.6 * (1.0 + 0.36) / 12.0, 1e-16);
  // A rounded square with r = w/2 is a disk.
  const Shape round = Shape::rectangle({0.8, 0.8}, 0.4);
  EXPECT_NEAR(round.area(), pi * 0.16, 1e-15);
  EXPECT_NEAR(round.second_moment(), 0.5 * pi * std::pow(0.4, 4), 1e-15);
  // The L: two bars; centroid and J by the parallel-axis theorem.
  const Shape l = Shape::polygon(l_vertices());
  const double a1 = 0.4, a2 = 0.24;
  const Vec2 c1{0.5, 0.2}, c2{0.2, 0.7};
  const Vec2 c = (1.0 / (a1 + a2)) * (a1 * c1 + a2 * c2);
  EXPECT_NEAR(l.area(), a1 + a2, 1e-15);
  EXPECT_NEAR(norm(l.centroid_offset() - c), 0.0, 1e-15);
  const double j =
      a1 * (1.0 + 0.16) / 12.0 + a1 * norm2(c1 - c) + a2 * (0.16 + 0.36) / 12.0 + a2 * norm2(c2 - c);
  EXPECT_NEAR(l.second_moment(), j, 1e-15);
  for (const Shape& s : all_kinds()) {
    if (s.kind() != ShapeKind::polygon) {
      EXPECT_EQ(norm(s.centroid_offset()), 0.0);
    }
  }
}

TEST(Shape, RoundedRectangleMomentsMatchAFinePolygon) {
  for (double r : {0.05, 0.15, 0.3}) {
    const Shape s = Shape::rectangle({1.0, 0.6}, r);
    const Shape fine = Shape::polygon(s.outline(2e-3));
    // The inscribed polygon misses h^2 / (12 r) per unit length of arc (pi h^2 / 6 in all), h the spacing.
    EXPECT_NEAR(fine.area() / s.area(), 1.0, 1e-5) << r;
    EXPECT_NEAR(fine.second_moment() / s.second_moment(), 1.0, 1e-5) << r;
    EXPECT_NEAR(norm(fine.centroid_offset()), 0.0, 1e-12);
  }
}

TEST(Shape, FineRegularPolygonApproachesTheDisk) {
  const int n = 720;
  const double radius = 0.5;
  std::vector<Vec2> v;
  for (int k = 0; k < n; ++k)
    v.push_back(radius * Vec2{std::cos(2.0 * pi * k / n), std::sin(2.0 * pi * k / n)});
  for (auto& p : v) p += Vec2{3.0, -1.0};
  const Shape polygon = Shape::polygon(v), disk = Shape::disk(2.0 * radius);
  EXPECT_NEAR(norm(polygon.centroid_offset() - Vec2{3.0, -1.0}), 0.0, 1e-12);
  // Relative deficits (2 pi / n)^2 / 6 of the area and (2 pi / n)^2 / 3 of J, to first order.
  const double e = std::pow(2.0 * pi / n, 2);
  EXPECT_NEAR(1.0 - polygon.area() / disk.area(), e / 6.0, 0.01 * e);
  EXPECT_NEAR(1.0 - polygon.second_moment() / disk.second_moment(), e / 3.0, 0.01 * e);
  EXPECT_NEAR(polygon.signed_distance({0.1, 0.2}), disk.signed_distance({0.1, 0.2}), e * radius);
}

TEST(Shape, NormalIsTheUnitGradient) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  for (const Shape& s : all_kinds()) {
    int checked = 0;
    const int total = 2000;
    for (int k = 0; k < total; ++k) {
      const Vec2 p{u(rng), u(rng)};
      const Vec2 n = s.normal(p);
      EXPECT_NEAR(norm(n), 1.0, 1e-14);
      auto gradient = [&](double h) {
        return (0.5 / h) * Vec2{s.signed_distance(p + Vec2{h, 0}) - s.signed_distance(p - Vec2{h, 0}),
                                s.signed_distance(p + Vec2{0, h}) - s.signed_distance(p - Vec2{0, h})};
      };
      const Vec2 g = gradient(1e-6);
      if (norm(g - gradient(5e-7)) > 1e-7) continue;  // a kink (the medial axis) between the samples
      ++checked;
      EXPECT_NEAR(norm(n - g), 0.0, 1e-6)
          << "kind " << static_cast<int>(s.kind()) << " at " << p.x << ", " << p.y;
    }
    EXPECT_GT(checked, 0.95 * total);
  }
}

TEST(Shape, OutlineIsCounterClockwiseOnTheShapeAndFinelySpaced) {
  for (const Shape& s : all_kinds())
    for (double spacing : {0.05, 0.013}) {
      const auto o = s.outline(spacing);
      ASSERT_GE(o.size(), 3u);
      double widest = 0.0;
      for (std::size_t i = 0; i < o.size(); ++i) {
        EXPECT_NEAR(s.signed_distance(o[i]), 0.0, 1e-12);
        widest = std::max(widest, norm(o[(i + 1) % o.size()] - o[i]));
      }
      EXPECT_LE(widest, spacing * (1.0 + 1e-9));
      EXPECT_GT(widest, 0.8 * spacing);
      EXPECT_NEAR(shoelace(o) / s.area(), 1.0, 0.01) << static_cast<int>(s.kind());
      EXPECT_GT(shoelace(o), 0.0);
    }
  const Shape l = Shape::polygon(l_vertices());
  const auto o = l.outline(0.07);
  for (const Vec2 v : l_vertices()) {
    const Vec2 s = v - l.centroid_offset();
    double nearest = 1.0;
    for (const Vec2 p : o) nearest = std::min(nearest, norm(p - s));
    EXPECT_LT(nearest, 1e-15);
  }
  // Ellipse by arc length: the gaps are all equal (to the quadrature's accuracy).
  const auto e = Shape::ellipse({0.5, 0.1}).outline(0.02);
  for (std::size_t i = 0; i < e.size(); ++i) {
    const Vec2 m = 0.5 * (e[i] + e[(i + 1) % e.size()]);
    EXPECT_GT(norm(e[(i + 1) % e.size()] - e[i]), 0.9 * 0.02) << "the gap after point " << i << " at " << m.x;
  }
}

TEST(Shape, SupportIsTheFarthestPointAlongTheDirection) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> angle(0.0, 2.0 * pi);
  for (const Shape& s : all_kinds()) {
    const auto outline = s.outline(1e-3);
    for (int k = 0; k < 200; ++k) {
      const double t = angle(rng);
      const Vec2 n{std::cos(t), std::sin(t)};
      const Vec2 p = s.support(n);
      EXPECT_NEAR(dot(p, n), s.extent(n), 1e-15);
      EXPECT_NEAR(s.signed_distance(p), 0.0, 1e-15);  // on the outline
      double farthest = -1.0;
      for (const Vec2 o : outline) farthest = std::max(farthest, dot(o, n));
      EXPECT_LE(farthest, dot(p, n) + 1e-15);
    }
  }
}

TEST(Shape, SupportClosedForms) {
  const double a = 0.5, b = 0.25;
  const Vec2 n{0.6, 0.8};
  EXPECT_NEAR(norm(Shape::disk(1.0).support(n) - 0.5 * n), 0.0, 1e-16);
  // Where the ellipse's normal (x / a^2, y / b^2) is along n.
  const Vec2 e = Shape::ellipse({a, b}).support(n);
  EXPECT_NEAR(norm(e - (1.0 / std::hypot(a * n.x, b * n.y)) * Vec2{a * a * n.x, b * b * n.y}), 0.0, 1e-16);
  EXPECT_NEAR(norm(Shape::ellipse({a, b}).support({0, -1}) - Vec2{0, -b}), 0.0, 0.0);
  // The rounded rectangle: the inner corner (0.35, 0.15) grown by r along n; a side facing n: its middle.
  const Shape rounded = Shape::rectangle({1.0, 0.6}, 0.15);
  EXPECT_NEAR(norm(rounded.support(n) - (Vec2{0.35, 0.15} + 0.15 * n)), 0.0, 1e-16);
  EXPECT_NEAR(norm(rounded.support({0, 1}) - Vec2{0, 0.3}), 0.0, 0.0);
  EXPECT_NEAR(norm(rounded.support({-1, 0}) - Vec2{-0.5, 0}), 0.0, 0.0);
  // The L: a vertex, or the middle of what faces n (a side, or two vertices apart: its convex hull's side).
  const Shape l = Shape::polygon(l_vertices());
  const Vec2 c = l.centroid_offset();
  EXPECT_NEAR(norm(l.support(n) - (Vec2{0.4, 1.0} - c)), 0.0, 1e-15);
  EXPECT_NEAR(norm(l.support({1, 0}) - (Vec2{1.0, 0.2} - c)), 0.0, 1e-15);
  EXPECT_NEAR(norm(l.support({0, -1}) - (Vec2{0.5, 0.0} - c)), 0.0, 1e-15);
  EXPECT_NEAR(norm(l.support((1.0 / std::sqrt(2.0)) * Vec2{1, 1}) - (Vec2{0.7, 0.7} - c)), 0.0, 1e-15);
}

TEST(Shape, OutlinePointTracesTheOutline) {
  for (const Shape& s : all_kinds()) {
    const double length = s.outline_length();
    const int n = 4000;
    std::vector<Vec2> traced;
    for (int k = 0; k < n; ++k) {
      const double t = length * k / n, dt = 1e-3 * length / n;
      const Vec2 p = s.outline_point(t);
      traced.push_back(p);
      EXPECT_NEAR(s.signed_distance(p), 0.0, 1e-14);
      EXPECT_LE(norm(s.outline_point(t + dt) - p), dt * (1.0 + 1e-6));  // |dx/ds| <= 1
      EXPECT_NEAR(norm(s.outline_point(t + length) - p), 0.0, 1e-12);   // periodic
    }
    EXPECT_NEAR(shoelace(traced) / s.area(), 1.0, 1e-5) << static_cast<int>(s.kind());  // counter-clockwise
    EXPECT_NEAR(norm(s.outline_point(0.0) - s.outline(0.05).front()), 0.0, 1e-15);  // where outline starts
  }
  // The arc length, where it is one: a disk's circumference, a rounded rectangle's perimeter.
  EXPECT_NEAR(Shape::disk(1.0).outline_length(), pi, 1e-15);
  EXPECT_NEAR(Shape::rectangle({1.0, 0.6}, 0.15).outline_length(), 2.0 * (0.7 + 0.3) + 0.3 * pi, 1e-15);
  // Corners: a polygon's vertices and a sharp rectangle's four, in order along the outline; none if smooth.
  const Shape l = Shape::polygon(l_vertices());
  ASSERT_EQ(l.corners(), 6);
  for (int k = 0; k < 6; ++k)
    EXPECT_NEAR(norm(l.outline_point(l.corner(k)) - (l_vertices()[k] - l.centroid_offset())), 0.0, 1e-15);
  const Shape box = Shape::rectangle({1.0, 0.6}, 0.0);
  ASSERT_EQ(box.corners(), 4);
  for (int k = 0; k < 4; ++k) {
    const Vec2 p = box.outline_point(box.corner(k));
    EXPECT_NEAR(std::abs(p.x), 0.5, 1e-15);
    EXPECT_NEAR(std::abs(p.y), 0.3, 1e-15);
  }
  EXPECT_EQ(Shape::rectangle({1.0, 0.6}, 0.1).corners(), 0);
  EXPECT_EQ(Shape::ellipse({0.5, 0.2}).corners(), 0);
}

TEST(Shape, BadInputThrowsNamingTheKey) {
  auto message = [](auto make) {
    try {
      make();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string clockwise = message([] {
    return Shape::polygon({{0, 0}, {0, 1}, {1, 1}, {1, 0}}, "bodies.0.vertices");
  });
  EXPECT_EQ(clockwise.rfind("bodies.0.vertices", 0), 0u) << clockwise;
  EXPECT_NE(clockwise.find("counter-clockwise"), std::string::npos) << clockwise;
  const std::string bow_tie = message([] {
    return Shape::polygon({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, "bodies.2.vertices");
  });
  EXPECT_EQ(bow_tie.rfind("bodies.2.vertices", 0), 0u) << bow_tie;
  EXPECT_NE(bow_tie.find("intersects itself"), std::string::npos) << bow_tie;
  const std::string two = message([] { return Shape::polygon({{0, 0}, {1, 1}}, "key"); });
  EXPECT_EQ(two.rfind("key: a polygon needs at least 3 vertices", 0), 0u) << two;
  // A self-intersecting star with a positive area.
  const std::string star = message([] {
    return Shape::polygon({{0, 0}, {2, 0}, {2, 2}, {1, -1}, {0, 2}}, "star");
  });
  EXPECT_EQ(star.rfind("star: the polygon intersects itself", 0), 0u) << star;
  EXPECT_THROW(Shape::disk(0.0), InputError);
  EXPECT_THROW(Shape::disk(-1.0), InputError);
  EXPECT_THROW(Shape::ellipse({0.5, 0.0}), InputError);
  EXPECT_THROW(Shape::rectangle({1.0, -0.5}, 0.0), InputError);
  EXPECT_THROW(Shape::rectangle({1.0, 0.5}, 0.3), InputError);
  EXPECT_THROW(Shape::rectangle({1.0, 0.5}, -0.1), InputError);
  EXPECT_NO_THROW(Shape::rectangle({1.0, 0.5}, 0.25));
}

// Found by fuzz_case_file: an ellipse of semi-axis 8e307 has an infinite outline length, and the contact
// gap's outline sampling then converted NaN to int (undefined behaviour) while checking two such bodies.
TEST(Shape, TooLargeForADoubleIsRefused) {
  EXPECT_THROW(Shape::ellipse({8e307, 1.0}), InputError);           // outline length 2 pi a = inf
  EXPECT_THROW(Shape::ellipse({1e110, 1.0}), InputError);           // second moment ~ a^3 b = inf
  EXPECT_THROW(Shape::disk(1e160), InputError);                     // area pi r^2 = inf
  EXPECT_THROW(Shape::rectangle({1e100, 1e100}, 0.0), InputError);  // second moment
  EXPECT_THROW(Shape::polygon({{0, 0}, {1e200, 0}, {0, 1e200}}, "bodies.0.vertices"), InputError);
  EXPECT_NO_THROW(Shape::ellipse({1e70, 1.0}));
  EXPECT_NO_THROW(Shape::disk(1e70));
}

TEST(PlacedShape, MapsBetweenTheFrames) {
  const Shape s = Shape::rectangle({1.0, 0.4}, 0.0);
  const PlacedShape placed{&s, {2.0, 3.0}, 0.5 * pi};  // the long side along y
  EXPECT_NEAR(norm(placed.to_world({0.5, 0.0}) - Vec2{2.0, 3.5}), 0.0, 1e-15);
  EXPECT_NEAR(norm(placed.to_body({2.0, 3.5}) - Vec2{0.5, 0.0}), 0.0, 1e-15);
  EXPECT_NEAR(placed.signed_distance({2.0, 4.0}), 0.5, 1e-15);
  EXPECT_NEAR(placed.signed_distance({2.5, 3.0}), 0.3, 1e-15);
  const Vec2 x{1.234, -0.5};
  EXPECT_NEAR(norm(placed.to_world(placed.to_body(x)) - x), 0.0, 1e-15);
}

}  // namespace
}  // namespace isph
