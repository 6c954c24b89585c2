// Bodies in case files: every shape, angle and motion read from TOML, and an InputError naming the key for
// each bad body (a clockwise or self-intersecting polygon, a key of another shape or motion, a body outside
// the box or overlapping another, an expression that does not parse).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "isph/cases/case_file.hpp"

namespace isph {
namespace {

std::string error_of_text(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    read_case_string(text, overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

void expect_contains(const std::string& message, const std::string& part) {
  EXPECT_NE(message.find(part), std::string::npos) << "\"" << part << "\" not in: " << message;
}

// A box 4 x 4 at resolution 10 with one body of the given keys at its centre.
std::string body_case(const std::string& keys) {
  return "[domain]\nwidth = 4.0\nheight = 4.0\n[numerics]\nresolution = 10\n[[bodies]]\ncenter = [2.0, "
         "2.0]\n" +
         keys;
}

TEST(BodyCases, EveryShapeAngleAndMotionIsRead) {
  const Model<2> c = read_case_string(body_case(
      "shape = \"polygon\"\nvertices = [[0, 0], [1, 0], [0, 1]]\nangle = 0.5\nmotion = \"prescribed\"\n"
      "velocity = [\"0.1 * t\", \"0\"]\nangular_velocity = \"sin(t)\"\n"));
  const BodySpec<2>& b = c.bodies[0];
  EXPECT_EQ(b.shape, ShapeKind::polygon);
  ASSERT_EQ(b.vertices.size(), 3u);
  EXPECT_EQ(b.vertices[2].y, 1.0);
  EXPECT_EQ(b.angle, 0.5);
  EXPECT_EQ(b.motion, Motion::prescribed);
  EXPECT_EQ(b.velocity[0], "0.1 * t");
  EXPECT_EQ(b.angular_velocity, "sin(t)");
  const Model<2> e = read_case_string(body_case("shape = \"ellipse\"\nsemi_axes = [0.4, 0.2]\n"));
  EXPECT_EQ(e.bodies[0].semi_axes.x, 0.4);
  const Model<2> r =
      read_case_string(body_case("shape = \"rectangle\"\nsize = [1.0, 0.5]\ncorner_radius = 0.1\n"));
  EXPECT_EQ(r.bodies[0].size.y, 0.5);
  EXPECT_EQ(r.bodies[0].corner_radius, 0.1);
  const Model<2> f =
      read_case_string(body_case("initial_velocity = [0.5, 0]\ninitial_angular_velocity = 2.0\n"));
  EXPECT_EQ(f.bodies[0].initial_velocity.x, 0.5);
  EXPECT_EQ(f.bodies[0].initial_angular_velocity, 2.0);
  EXPECT_EQ(read_case_string(body_case("motion = \"fixed\"\n")).bodies[0].motion, Motion::fixed);
}

TEST(BodyCases, APhysicalCaseScalesTheShapesLengths) {
  const Model<2> c = read_case_string(
      "[physical]\nlength = 0.5\ndensity = 1.0\nviscosity = 0.01\ngravity = 9.81\n[domain]\nwidth = 2.0\n"
      "height = 2.0\n[numerics]\nresolution = 10\n[[bodies]]\ncenter = [1.0, 1.0]\nshape = \"polygon\"\n"
      "vertices = [[0, 0], [0.5, 0], [0, 0.5]]\ninitial_angular_velocity = 1.0\n");
  EXPECT_DOUBLE_EQ(c.bodies[0].vertices[1].x, 1.0);  // 0.5 / L
  EXPECT_DOUBLE_EQ(c.bodies[0].center.x, 2.0);
  EXPECT_DOUBLE_EQ(c.bodies[0].initial_angular_velocity, 0.5 / std::sqrt(9.81 * 0.5));  // times L / U
}

TEST(BodyCasesErrors, BadPolygonsNameTheVertices) {
  expect_contains(error_of_text(body_case("shape = \"polygon\"\nvertices = [[0, 0], [0, 1], [1, 0]]\n")),
                  "bodies.0.vertices");  // clockwise
  expect_contains(
      error_of_text(body_case("shape = \"polygon\"\nvertices = [[0, 0], [1, 1], [1, 0], [0, 1]]\n")),
      "bodies.0.vertices");  // a bow tie
  expect_contains(error_of_text(body_case("shape = \"polygon\"\nvertices = [[0, 0], [1, 0]]\n")),
                  "bodies.0.vertices");
  expect_contains(error_of_text(body_case("shape = \"polygon\"\n")), "bodies.0.vertices");
  expect_contains(error_of_text(body_case("shape = \"polygon\"\nvertices = [[0, 0], [1]]\n")),
                  "bodies.0.vertices[1]");
}

TEST(BodyCasesErrors, AKeyOfAnotherShapeOrMotionIsRejected) {
  const std::string message = error_of_text(body_case("semi_axes = [0.4, 0.2]\n"));
  expect_contains(message, "bodies.0.semi_axes");
  expect_contains(message, "shape = \"disk\"");
  expect_contains(error_of_text(body_case("shape = \"ellipse\"\ndiameter = 1.0\n")), "bodies.0.diameter");
  expect_contains(error_of_text(body_case("shape = \"rectangle\"\nvertices = [[0, 0], [1, 0], [0, 1]]\n")),
                  "bodies.0.vertices");
  expect_contains(error_of_text(body_case("angular_velocity = \"1\"\n")), "bodies.0.angular_velocity");
  expect_contains(error_of_text(body_case("motion = \"fixed\"\ninitial_velocity = [1, 0]\n")),
                  "bodies.0.initial_velocity");
  expect_contains(error_of_text(body_case("shape = \"hexagon\"\n")), "bodies.0.shape");
}

TEST(BodyCases, ANoSlipSurfaceIsReadForAHeldBody) {
  const Model<2> f = read_case_string(body_case("motion = \"fixed\"\nsurface = \"no_slip\"\n"));
  EXPECT_TRUE(f.bodies[0].no_slip());
  EXPECT_EQ(f.bodies[0].blended_viscosity_ratio(), 1.0);
  const Model<2> paper = read_case_string(body_case("viscosity_ratio = 10\n"));
  EXPECT_FALSE(paper.bodies[0].no_slip());
  EXPECT_EQ(paper.bodies[0].blended_viscosity_ratio(), 10.0);
}

TEST(BodyCasesErrors, ANoSlipSurfaceOnAFreeBodyOrWithItsViscosityOrTheImplicitStepIsRejected) {
  const std::string free = error_of_text(body_case("surface = \"no_slip\"\n"));
  expect_contains(free, "bodies.0.surface");
  expect_contains(free, "fixed or prescribed");
  expect_contains(
      error_of_text(body_case("motion = \"fixed\"\nsurface = \"no_slip\"\nviscosity_ratio = 10\n")),
      "bodies.0.viscosity_ratio");
  const std::string implicit = error_of_text(body_case("motion = \"fixed\"\nsurface = \"no_slip\"\n"),
                                             {"numerics.viscous_step=implicit"});
  expect_contains(implicit, "bodies.0.surface");
  expect_contains(implicit, "implicit");
  expect_contains(error_of_text(body_case("surface = \"rough\"\n")), "bodies.0.surface");
}

TEST(BodyCasesErrors, BadDimensionsNameTheirKey) {
  expect_contains(error_of_text(body_case("shape = \"ellipse\"\nsemi_axes = [0.4, -0.2]\n")),
                  "bodies.0.semi_axes");
  expect_contains(error_of_text(body_case("shape = \"rectangle\"\nsize = [1.0, 0.5]\ncorner_radius = 0.3\n")),
                  "bodies.0.corner_radius");
}

TEST(BodyCasesErrors, ABodyOutsideTheBoxOrOverlappingAnotherNamesItsCentre) {
  // An ellipse whose centre is well inside but whose major axis reaches past the wall.
  const std::string outside = error_of_text(body_case("shape = \"ellipse\"\nsemi_axes = [2.5, 0.2]\n"));
  expect_contains(outside, "bodies.0.center");
  expect_contains(outside, "outside the box");
  // Turned by pi/2 the same ellipse reaches past the top and bottom walls instead.
  expect_contains(
      error_of_text(body_case("shape = \"ellipse\"\nsemi_axes = [2.5, 0.2]\nangle = 1.5707963\n")),
      "bodies.0.center");
  const std::string two =
      body_case("shape = \"rectangle\"\nsize = [1.0, 0.2]\n") +
      "[[bodies]]\nshape = \"ellipse\"\nsemi_axes = [0.3, 0.1]\ncenter = [2.7, 2.0]\n";  // overlap at
                                                                                         // x 2.4-2.5
  const std::string overlap = error_of_text(two);
  expect_contains(overlap, "bodies.1.center");
  expect_contains(overlap, "overlaps");
  EXPECT_NO_THROW(read_case_string(two, {"bodies.1.center=[2.95, 2.0]"}));  // 0.15 apart, dx = 0.1
}

TEST(BodyCasesErrors, AnExpressionThatDoesNotParseNamesTheKey) {
  const std::string message =
      error_of_text(body_case("motion = \"prescribed\"\nangular_velocity = \"sin(t\"\n"));
  expect_contains(message, "bodies.0.angular_velocity");
  expect_contains(message, "expression");
  expect_contains(error_of_text(body_case("motion = \"prescribed\"\nvelocity = [\"x\", \"0\"]\n")),
                  "bodies.0.velocity");  // x is no variable of a body's motion
}

}  // namespace
}  // namespace isph
