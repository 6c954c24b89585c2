// The case reader: shipped cases, defaults, --set overrides, and an InputError naming the key (and the line)
// for each kind of bad input.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "isph/cases/case_file.hpp"

namespace isph {
namespace {

// The message of the InputError that `action` throws; a test failure when it throws none.
std::string error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

std::string error_of_text(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return error_of([&] { read_case_string(text, overrides); });
}

void expect_contains(const std::string& message, const std::string& part) {
  EXPECT_NE(message.find(part), std::string::npos) << "\"" << part << "\" not in: " << message;
}

// A valid case with a single default body; the tests below add to it.
const std::string kOneBody = "[[bodies]]\n";

// ---- Shipped cases

struct PaperCase {
  const char* name;
  double viscosity_ratio;
  Blending blending;
  ViscousStep viscous_step;
};

TEST(ShippedCases, PaperTable1CasesParseWithTheirViscosityRatioAndBlending) {
  const std::vector<PaperCase> table1 = {
      {"C1", 1, Blending::harmonic, ViscousStep::explicit_euler},
      {"C3", 3, Blending::harmonic, ViscousStep::explicit_euler},
      {"C10", 10, Blending::harmonic, ViscousStep::explicit_euler},
      {"C30", 30, Blending::harmonic, ViscousStep::explicit_euler},
      {"C100", 100, Blending::harmonic, ViscousStep::explicit_euler},
      {"C300", 300, Blending::harmonic, ViscousStep::backward_euler},
      {"C1000", 1000, Blending::harmonic, ViscousStep::backward_euler},
      {"C100A", 100, Blending::arithmetic, ViscousStep::backward_euler},  // notes §10
  };
  for (const PaperCase& expected : table1) {
    SCOPED_TRACE(expected.name);
    const Model<2> c = read_case_file(std::string(ISPH_SOURCE_DIR "/cases/paper/") + expected.name + ".toml");
    EXPECT_EQ(c.name, expected.name);
    EXPECT_DOUBLE_EQ(c.domain.width, 8.0);
    EXPECT_DOUBLE_EQ(c.domain.height, 24.0);
    EXPECT_DOUBLE_EQ(c.fluid.reynolds, 39.1);
    ASSERT_EQ(c.bodies.size(), 1u);
    EXPECT_DOUBLE_EQ(c.bodies[0].diameter, 1.0);
    EXPECT_DOUBLE_EQ(c.bodies[0].center.x, 4.0);
    EXPECT_DOUBLE_EQ(c.bodies[0].center.y, 16.0);
    EXPECT_DOUBLE_EQ(c.bodies[0].density_ratio, 1.25);
    EXPECT_DOUBLE_EQ(c.bodies[0].viscosity_ratio, expected.viscosity_ratio);
    EXPECT_EQ(c.numerics.viscosity_blending, expected.blending);
    EXPECT_EQ(c.numerics.density_blending, expected.blending);
    EXPECT_EQ(c.numerics.viscous_step, expected.viscous_step);
    EXPECT_FALSE(c.numerics.viscous_limit);  // the CFL step for all: C100A is implicit
    EXPECT_DOUBLE_EQ(c.numerics.resolution, 18.0);
    EXPECT_DOUBLE_EQ(c.numerics.end_time, 40.0);
  }
}

TEST(ShippedCases, ExamplesParse) {
  const Model<2> drafting = read_case_file(ISPH_SOURCE_DIR "/cases/examples/two_disks_drafting.toml");
  EXPECT_EQ(drafting.bodies.size(), 2u);
  EXPECT_DOUBLE_EQ(drafting.bodies[0].density_ratio, 1.5);
  EXPECT_NEAR(drafting.fluid.reynolds, 391.5, 0.1);
  const Model<2> rest = read_case_file(ISPH_SOURCE_DIR "/cases/examples/lattice_rest.toml");
  EXPECT_EQ(rest.numerics.layout, Layout::lattice);
  EXPECT_DOUBLE_EQ(rest.bodies.at(0).density_ratio, 1.0);
}

// ---- Defaults

TEST(CaseFile, OmittedKeysTakeTheDefaultsOfCaseHpp) {
  const Model<2> c = read_case_string(kOneBody, {}, "minimal");
  const Model<2> defaults;
  const BodySpec<2> body;
  EXPECT_EQ(c.name, "minimal");
  EXPECT_EQ(c.domain.width, defaults.domain.width);
  EXPECT_EQ(c.domain.height, defaults.domain.height);
  EXPECT_EQ(c.fluid.reynolds, defaults.fluid.reynolds);
  ASSERT_EQ(c.bodies.size(), 1u);
  EXPECT_EQ(c.bodies[0].shape, body.shape);
  EXPECT_EQ(c.bodies[0].viscosity_ratio, body.viscosity_ratio);
  EXPECT_EQ(c.bodies[0].center.y, body.center.y);
  EXPECT_EQ(c.numerics.resolution, defaults.numerics.resolution);
  EXPECT_EQ(c.numerics.kernel, defaults.numerics.kernel);
  EXPECT_EQ(c.numerics.colour_kernel, defaults.numerics.colour_kernel);
  EXPECT_EQ(c.numerics.ppe_solver, defaults.numerics.ppe_solver);
  EXPECT_EQ(c.numerics.ppe_max_iterations, defaults.numerics.ppe_max_iterations);
  EXPECT_EQ(c.numerics.viscous_limit, defaults.numerics.viscous_limit);
  EXPECT_EQ(c.output.snapshot_interval, defaults.output.snapshot_interval);
  EXPECT_EQ(c.output.plots, defaults.output.plots);
}

TEST(CaseFile, IntegersAreAcceptedWhereNumbersAreExpected) {
  const Model<2> c = read_case_string("[fluid]\nreynolds = 40\n[[bodies]]\ncenter = [4, 12]\n");
  EXPECT_DOUBLE_EQ(c.fluid.reynolds, 40.0);
  EXPECT_DOUBLE_EQ(c.bodies[0].center.y, 12.0);
}

TEST(CaseFile, BlendingSetsBothAndASpecificKeyWins) {
  const Model<2> c =
      read_case_string(kOneBody + "[numerics]\nblending = \"arithmetic\"\ndensity_blending = \"harmonic\"\n");
  EXPECT_EQ(c.numerics.viscosity_blending, Blending::arithmetic);
  EXPECT_EQ(c.numerics.density_blending, Blending::harmonic);
}

TEST(CaseFile, GivenBodiesAreReadInOrder) {
  const Model<2> c = read_case_string("[[bodies]]\ncenter = [4.0, 18.0]\n[[bodies]]\ncenter = [4.0, 16.5]\n");
  ASSERT_EQ(c.bodies.size(), 2u);
  EXPECT_DOUBLE_EQ(c.bodies[0].center.y, 18.0);
  EXPECT_DOUBLE_EQ(c.bodies[1].center.y, 16.5);
}

// ---- Overrides (--set)

TEST(CaseOverrides, NumberIntoAFileKey) {
  const Model<2> c = read_case_file(ISPH_SOURCE_DIR "/cases/paper/C100.toml", {"numerics.resolution=10"});
  EXPECT_DOUBLE_EQ(c.numerics.resolution, 10.0);
}

TEST(CaseOverrides, BodyDensityAndCentreArray) {
  const Model<2> c = read_case_file(ISPH_SOURCE_DIR "/cases/paper/C100.toml",
                                 {"bodies.0.density_ratio=1.0", "bodies.0.center=[3.0, 16.0]"});
  EXPECT_DOUBLE_EQ(c.bodies[0].density_ratio, 1.0);
  EXPECT_DOUBLE_EQ(c.bodies[0].center.x, 3.0);
  EXPECT_DOUBLE_EQ(c.bodies[0].center.y, 16.0);
}

TEST(CaseOverrides, QuotedAndBareWordStrings) {
  EXPECT_EQ(read_case_string(kOneBody, {"numerics.kernel=\"cubic\""}).numerics.kernel, KernelKind::cubic);
  EXPECT_EQ(read_case_string(kOneBody, {"numerics.kernel=cubic"}).numerics.kernel, KernelKind::cubic);
  EXPECT_EQ(read_case_string(kOneBody, {" numerics.layout = lattice "}).numerics.layout, Layout::lattice);
}

TEST(CaseOverrides, BlendingOverrideReplacesBothSpecificKeysOfTheFile) {
  const Model<2> c = read_case_string(kOneBody + "[numerics]\nviscosity_blending = \"harmonic\"\n",
                                   {"numerics.blending=arithmetic"});
  EXPECT_EQ(c.numerics.viscosity_blending, Blending::arithmetic);
  EXPECT_EQ(c.numerics.density_blending, Blending::arithmetic);
}

TEST(CaseOverrides, MissingSectionIsCreatedAndIndexNAppendsABody) {
  const Model<2> c = read_case_string(kOneBody, {"output.plots=false", "bodies.1.center=[4.0, 10.0]"});
  EXPECT_FALSE(c.output.plots);
  ASSERT_EQ(c.bodies.size(), 2u);
  EXPECT_DOUBLE_EQ(c.bodies[1].center.y, 10.0);
  EXPECT_DOUBLE_EQ(c.bodies[1].diameter, BodySpec<2>{}.diameter);
}

TEST(CaseOverrides, BadSyntaxNamesTheKey) {
  const std::string message = error_of_text(kOneBody, {"numerics.resolution"});
  expect_contains(message, "numerics.resolution");
  expect_contains(message, "key=value");
  expect_contains(error_of_text(kOneBody, {"numerics..resolution=4"}), "numerics..resolution");
}

TEST(CaseOverrides, UnknownKeyIsAnErrorFromSet) {
  const std::string message = error_of_text(kOneBody, {"numerics.resolutoin=10"});
  expect_contains(message, "unknown key \"numerics.resolutoin\"");
  expect_contains(message, "(from --set)");
}

TEST(CaseOverrides, ValuesPassTheSameChecks) {
  const std::string range = error_of_text(kOneBody, {"numerics.resolution=3"});
  expect_contains(range, "numerics.resolution");
  expect_contains(range, "(from --set)");
  expect_contains(error_of_text(kOneBody, {"numerics.resolution=ten"}),
                  "numerics.resolution must be a number");
  expect_contains(error_of_text(kOneBody, {"bodies.5.diameter=1"}), "bodies.5.diameter");
}

// ---- Bad input: an InputError naming the key and the line

TEST(CaseFileErrors, UnknownKey) {
  const std::string message = error_of_text("[[bodies]]\n\n[numerics]\nresolutoin = 10\n");
  expect_contains(message, "case:4:");
  expect_contains(message, "unknown key \"numerics.resolutoin\"");
  expect_contains(message, "did you mean \"resolution\"");
  expect_contains(error_of_text("[[bodies]]\ncentre = [4, 16]\n"), "case:2: unknown key \"bodies.0.centre\"");
  expect_contains(error_of_text(kOneBody + "[numerix]\n"), "unknown section \"[numerix]\"");
}

// The helper ranks' key, retired: the message says what replaced it, in a file and from --set.
TEST(CaseFileErrors, TheRetiredPpeRanksNamesMpirun) {
  const std::string message = error_of_text("[[bodies]]\n\n[numerics]\nppe_ranks = 2\n");
  expect_contains(message, "case:4:");
  expect_contains(message, "\"numerics.ppe_ranks\" is retired");
  expect_contains(message, "mpirun -np N isph run CASE");
  expect_contains(error_of_text(kOneBody, {"numerics.ppe_ranks=1"}), "\"numerics.ppe_ranks\" is retired");
}

TEST(CaseFileErrors, WrongType) {
  const std::string message = error_of_text("[fluid]\nreynolds = \"high\"\n" + kOneBody);
  expect_contains(message, "case:2:");
  expect_contains(message, "fluid.reynolds must be a number, not a string");
  expect_contains(error_of_text(kOneBody + "[numerics]\nppe_max_iterations = 10.5\n"),
                  "numerics.ppe_max_iterations must be an integer");
  expect_contains(error_of_text(kOneBody + "[output]\nplots = \"yes\"\n"),
                  "output.plots must be true or false");
  expect_contains(error_of_text("[[bodies]]\ncenter = [1, 2, 3]\n"), "bodies.0.center must be [x, y]");
  expect_contains(error_of_text("[bodies]\ndiameter = 1\n"), "[[bodies]]");
}

TEST(CaseFileErrors, NegativeViscosityRatio) {
  const std::string message = error_of_text("[[bodies]]\nviscosity_ratio = -1.0\n");
  expect_contains(message, "case:2:");
  expect_contains(message, "bodies.0.viscosity_ratio");
  expect_contains(message, "viscosity");
  expect_contains(error_of_text("[[bodies]]\nviscosity_ratio = 0\n"), "bodies.0.viscosity_ratio");
}

TEST(CaseFileErrors, ZeroReynoldsNumber) {
  const std::string message = error_of_text(kOneBody + "[fluid]\nreynolds = 0.0\n");
  expect_contains(message, "case:3:");
  expect_contains(message, "fluid.reynolds");
}

TEST(CaseFileErrors, ResolutionBelowFour) {
  const std::string message = error_of_text(kOneBody + "[numerics]\nresolution = 3\n");
  expect_contains(message, "case:3:");
  expect_contains(message, "numerics.resolution = 3 is out of range: it must be >= 4");
}

TEST(CaseFileErrors, OtherRanges) {
  expect_contains(error_of_text(kOneBody + "[numerics]\ncfl = 1.5\n"), "numerics.cfl");
  expect_contains(error_of_text(kOneBody + "[numerics]\nh_over_dx = 0.5\n"), "numerics.h_over_dx");
  expect_contains(error_of_text(kOneBody + "[numerics]\nppe_tolerance = 1\n"), "numerics.ppe_tolerance");
  expect_contains(error_of_text(kOneBody + "[numerics]\ndt_min = 0.2\n"), "numerics.dt_min");
  expect_contains(error_of_text(kOneBody + "[numerics]\nring_offset = 1.0\n"), "numerics.ring_offset");
  expect_contains(error_of_text(kOneBody + "[domain]\nwidth = inf\n"),
                  "domain.width must be a finite number");
}

TEST(CaseFileErrors, BodyOutsideTheBox) {
  const std::string message = error_of_text("[[bodies]]\ncenter = [9.0, 16.0]\n");
  expect_contains(message, "case:2:");
  expect_contains(message, "bodies.0.center");
  expect_contains(message, "outside the box");
}

TEST(CaseFileErrors, BodyTouchingOrTooCloseToAWall) {
  const std::string touching = error_of_text("[[bodies]]\ncenter = [0.5, 16.0]\n");
  expect_contains(touching, "case:2:");
  expect_contains(touching, "bodies.0.center");
  expect_contains(touching, "touches a wall");
  expect_contains(error_of_text("[[bodies]]\ncenter = [4.0, 23.46]\n"), "closer than one particle spacing");
  // Exactly one dx = 0.1 to spare is enough.
  EXPECT_NO_THROW(read_case_string("[[bodies]]\ncenter = [0.6, 16.0]\n[numerics]\nresolution = 10\n"));
}

TEST(CaseFileErrors, OverlappingBodies) {
  const std::string message =
      error_of_text("[[bodies]]\ncenter = [4.0, 16.0]\n[[bodies]]\ncenter = [4.0, 16.5]\n");
  expect_contains(message, "case:4:");
  expect_contains(message, "bodies.1.center");
  expect_contains(message, "overlaps body 0");
}

// Found by fuzz_case_file (fuzz/corpus/fuzz_case_file/regression_huge_ellipses.toml): two ellipses of
// semi-axis 8e307 side by side in a box 1.7e308 wide reached the contact gap with an infinite outline.
TEST(CaseFileErrors, ShapeTooLargeForADouble) {
  const std::string message = error_of_text(
      "[domain]\nwidth = 1.7e308\nheight = 40.0\n"
      "[[bodies]]\nshape = \"ellipse\"\nsemi_axes = [8e307, 1.0]\ncenter = [8.5e307, 10.0]\n"
      "[[bodies]]\nshape = \"ellipse\"\nsemi_axes = [8e307, 1.0]\ncenter = [8.5e307, 20.0]\n");
  expect_contains(message, "case:6: bodies.0.semi_axes: ellipse: the shape is too large");
}

// Found by make fuzz-runs (fuzz/runs/disk_wider_than_its_period.toml): a disk of diameter 2.04 in the
// periodic 0.1 x 0.1 cell of the cylinder array passed check, and its run hung in the set-up.
TEST(CaseFileErrors, BodyTooCloseToItsOwnPeriodicImage) {
  // Periodic in x (2 wide, walls 4 apart), or in both directions (2 x 1.05); dx = 0.1.
  auto periodic_case = [](const std::string& sides, double height, double diameter) {
    return fmt::format(
        "[domain]\nwidth = 2.0\nheight = {}\n[boundaries]\n{}\n[numerics]\nlayout = \"body_fitted\"\n"
        "resolution = 10\n[[bodies]]\ncenter = [1.0, {}]\ndiameter = {}\n",
        height, sides, 0.5 * height, diameter);
  };
  const std::string x = "left = \"periodic\"\nright = \"periodic\"";
  const std::string wider = error_of_text(periodic_case(x, 4.0, 2.5));
  expect_contains(wider, "bodies.0.diameter");
  expect_contains(wider, "overlaps its own periodic image at [2, 0]");
  expect_contains(error_of_text(periodic_case(x, 4.0, 1.95)), "is 0.05, less than dx = 0.1, from its own");
  EXPECT_NO_THROW(read_case_string(periodic_case(x, 4.0, 1.9)));
  const std::string xy = x + "\nbottom = \"periodic\"\ntop = \"periodic\"";
  expect_contains(error_of_text(periodic_case(xy, 1.05, 1.0)), "its own periodic image at [0, 1.05]");
  EXPECT_NO_THROW(read_case_string(periodic_case(xy, 1.2, 1.0)));
}

// A case without [[bodies]] is a fluid alone (the verification flows).
TEST(CaseFile, NoBodyIsAFluidAlone) {
  EXPECT_TRUE(read_case_string("[fluid]\nreynolds = 39.1\n").bodies.empty());
}

TEST(CaseFileErrors, MissingFile) {
  const std::string message = error_of([] { read_case_file("no/such/case.toml"); });
  expect_contains(message, "cannot open case file \"no/such/case.toml\"");
}

TEST(CaseFileErrors, MalformedToml) {
  const std::string message = error_of_text("[[bodies]]\n[fluid\nreynolds = 1\n");
  expect_contains(message, "case:2:");
  expect_contains(message, "malformed TOML");
}

TEST(CaseFileErrors, UnknownKernelName) {
  const std::string message = error_of_text(kOneBody + "[numerics]\nkernel = \"quintik\"\n");
  expect_contains(message, "case:3:");
  expect_contains(message, "numerics.kernel");
  expect_contains(message, "\"quintic\", \"cubic\", \"wendland\"");
  expect_contains(error_of_text("[[bodies]]\nshape = \"square\"\n"), "bodies.0.shape");
}

TEST(Validate, ProgrammaticCasesAreCheckedToo) {
  Model<2> c;
  EXPECT_NO_THROW(validate(c));  // a fluid alone
  c.bodies.emplace_back();
  EXPECT_NO_THROW(validate(c));
  c.bodies[0].shape = ShapeKind::polygon;  // with no vertices
  expect_contains(error_of([&] { validate(c); }), "bodies.0.vertices");
  c.bodies[0].shape = ShapeKind::disk;
  c.numerics.max_velocity = 0;
  expect_contains(error_of([&] { validate(c); }), "numerics.max_velocity");
}

// ---- Boundaries, forcing, initial flow, physical units

constexpr const char* kChannel = R"(
[domain]
width = 1.0
height = 1.0
[boundaries]
left = "periodic"
right = "periodic"
top = { type = "wall", velocity = [1.0, 0.0] }
[forcing]
gravity = [0.0, 0.0]
body_force = [2.0, 0.0]
[numerics]
layout = "lattice"
resolution = 20
)";

TEST(CaseFileBoundaries, SidesForcingAndInitialFlowAreRead) {
  const Model<2> c =
      read_case_string(kChannel, {"initial.velocity=[\"sin(2*_pi*y)\", \"0\"]", "boundaries.bottom=slip"});
  EXPECT_EQ(c.domain.sides[left_side].kind, SideKind::periodic);
  EXPECT_EQ(c.domain.sides[right_side].kind, SideKind::periodic);
  EXPECT_EQ(c.domain.sides[bottom_side].kind, SideKind::slip);
  EXPECT_EQ(c.domain.sides[top_side].kind, SideKind::wall);
  EXPECT_EQ(c.domain.sides[top_side].velocity.x, 1.0);
  EXPECT_TRUE(c.domain.periodic_x());
  EXPECT_FALSE(c.domain.periodic_y());
  EXPECT_EQ(c.forcing.gravity.y, 0.0);
  EXPECT_EQ(c.forcing.body_force.x, 2.0);
  EXPECT_EQ(c.initial.velocity[0], "sin(2*_pi*y)");
  EXPECT_TRUE(c.bodies.empty());
  // --set into a side's table.
  EXPECT_EQ(
      read_case_string(kChannel, {"boundaries.top.velocity=[2.5, 0]"}).domain.sides[top_side].velocity.x,
      2.5);
}

TEST(CaseFileBoundaries, EveryBadSideNamesItsKey) {
  expect_contains(error_of_text(kChannel, {"boundaries.right=wall"}),
                  "boundaries.left = \"periodic\" must pair");
  expect_contains(error_of_text(kChannel, {"boundaries.top.velocity=[1.0, 0.5]"}), "boundaries.top.velocity");
  expect_contains(error_of_text(kChannel, {"boundaries.top.velocity=[1.0, 0.5]"}), "normal component");
  expect_contains(error_of_text(kChannel, {"boundaries.bottom={type=\"slip\", velocity=[1, 0]}"}),
                  "only a \"wall\" side can move");
  expect_contains(error_of_text(kChannel, {"boundaries.bottom=open"}),
                  "unknown value \"open\" for boundaries.bottom");
  expect_contains(error_of_text(kChannel, {"boundaries.bottom={kind=\"wall\"}"}), "boundaries.bottom.kind");
  expect_contains(error_of_text(kChannel, {"numerics.layout=rings"}), "numerics.layout");
  expect_contains(error_of_text(kChannel, {"domain.width=0.2"}), "domain.width");
  expect_contains(error_of_text(kChannel, {"boundaries.side=wall"}), "unknown key \"boundaries.side\"");
}

TEST(CaseFileBoundaries, AnExpressionThatDoesNotParseNamesTheKey) {
  const std::string message = error_of_text(kChannel, {"initial.velocity=[\"sin(2*_pi*y\", \"0\"]"});
  expect_contains(message, "initial.velocity");
  expect_contains(message, "not a valid expression");
  expect_contains(error_of_text(kChannel, {"initial.velocity=[\"z\", \"0\"]"}), "initial.velocity");
  expect_contains(error_of_text(kChannel, {"initial.velocity=[\"1\"]"}), "two expressions");
}

TEST(CaseFileBoundaries, ABodyMayCrossAPeriodicSideButNotAWall) {
  const std::string body = "\n[[bodies]]\ndiameter = 0.4\ncenter = [0.05, 0.5]\n";
  EXPECT_NO_THROW(read_case_string(std::string(kChannel) + body));  // across x = 0, periodic
  const std::string message =
      error_of_text(std::string(kChannel) + body, {"boundaries.left=wall", "boundaries.right=wall"});
  expect_contains(message, "bodies.0.center");
  expect_contains(message, "reaches outside the box");
  expect_contains(
      error_of_text(std::string(kChannel) + "\n[[bodies]]\ndiameter = 0.4\ncenter = [0.5, 0.9]\n"),
      "bodies.0.center");
  // Two bodies overlap across the seam.
  expect_contains(
      error_of_text(std::string(kChannel) + body + "\n[[bodies]]\ndiameter = 0.4\ncenter = [0.9, 0.5]\n"),
      "overlaps body 0");
}

TEST(CaseFilePhysical, ScalesTheCaseAndSetsTheReynoldsNumber) {
  // Glowinski-like units (cgs): a disk of 0.25 cm in a 2 cm wide box, water, g = 981 cm/s^2.
  const Model<2> c = read_case_string(R"(
[physical]
length = 0.25
density = 1.0
viscosity = 0.01
gravity = 981.0
[domain]
width = 2.0
height = 6.0
[[bodies]]
diameter = 0.25
center = [1.0, 4.0]
[numerics]
resolution = 12.0
end_time = 0.5
)");
  const double U = std::sqrt(981.0 * 0.25);
  EXPECT_NEAR(c.fluid.reynolds, 1.0 * U * 0.25 / 0.01, 1e-9);
  EXPECT_DOUBLE_EQ(c.domain.width, 8.0);
  EXPECT_DOUBLE_EQ(c.domain.height, 24.0);
  EXPECT_DOUBLE_EQ(c.bodies[0].diameter, 1.0);
  EXPECT_DOUBLE_EQ(c.bodies[0].center.y, 16.0);
  EXPECT_DOUBLE_EQ(c.numerics.resolution, 12.0) << "particles per L in either units";
  EXPECT_NEAR(c.numerics.end_time, 0.5 * U / 0.25, 1e-12);
  EXPECT_EQ(c.numerics.dt_max, Numerics{}.dt_max) << "a default is already in case units";
  EXPECT_EQ(c.forcing.gravity.y, -1.0);
  expect_contains(error_of_text("[physical]\nlength = 1.0\n[fluid]\nreynolds = 3.0\n"), "fluid.reynolds");
  expect_contains(error_of_text("[physical]\nlength = 1.0\n"), "physical");
  expect_contains(error_of_text("[physical]\nvelocity = 2.0\n[forcing]\ngravity = [0.0, -1.0]\n"),
                  "forcing.gravity");
}

TEST(CaseFilePhysical, TheCgsExampleIsThePapersC100) {
  const Model<2> cgs = read_case_file(ISPH_SOURCE_DIR "/cases/examples/settling_disk_cgs.toml");
  const Model<2> c100 = read_case_file(ISPH_SOURCE_DIR "/cases/paper/C100.toml");
  ASSERT_TRUE(cgs.physical);
  EXPECT_NEAR(cgs.fluid.reynolds, c100.fluid.reynolds, 1e-8);
  EXPECT_DOUBLE_EQ(cgs.domain.width, c100.domain.width);
  EXPECT_DOUBLE_EQ(cgs.domain.height, c100.domain.height);
  ASSERT_EQ(cgs.bodies.size(), 1u);
  EXPECT_DOUBLE_EQ(cgs.bodies[0].diameter, c100.bodies[0].diameter);
  EXPECT_DOUBLE_EQ(cgs.bodies[0].center.x, c100.bodies[0].center.x);
  EXPECT_DOUBLE_EQ(cgs.bodies[0].center.y, c100.bodies[0].center.y);
  EXPECT_NEAR(cgs.numerics.end_time, c100.numerics.end_time, 1e-8);
  EXPECT_NEAR(cgs.numerics.dt_max, c100.numerics.dt_max, 1e-9);
  EXPECT_NEAR(cgs.output.snapshot_interval, c100.output.snapshot_interval, 1e-8);
  EXPECT_EQ(cgs.numerics.resolution, c100.numerics.resolution);
  ASSERT_TRUE(cgs.output.crossing_height && c100.output.crossing_height);
  EXPECT_NEAR(*cgs.output.crossing_height, *c100.output.crossing_height, 1e-12);
  EXPECT_EQ(cgs.forcing.gravity.y, -1.0);
}

// ---- The key listing and the docs

TEST(KeyListing, EveryKeyIsListedAndDocumented) {
  const std::string listing = describe_keys();
  std::ifstream in(ISPH_SOURCE_DIR "/docs/case-file.md");
  ASSERT_TRUE(in) << "docs/case-file.md is missing";
  std::stringstream docs;
  docs << in.rdbuf();
  const std::vector<std::string> names = key_names();
  for (const std::string& name : names) {
    expect_contains(listing, name);
    expect_contains(docs.str(), "`" + name + "`");
  }
  expect_contains(listing, "numerics.kernel = \"quintic\"");
}

// The quoted names of a listing line such as `one of "rings", "lattice": initial particle layout`.
std::vector<std::string> variant_names(const std::string& line) {
  std::vector<std::string> names;
  const auto start = line.find("one of ");
  if (start == std::string::npos) return names;
  std::istringstream list(line.substr(start + 7, line.find(':', start) - start - 7));
  for (std::string name; std::getline(list, name, ',');) names.push_back(name.substr(name.find('"')));
  return names;
}

TEST(KeyListing, EveryVariantNameIsDocumented) {
  std::ifstream in(ISPH_SOURCE_DIR "/docs/case-file.md");
  std::stringstream docs;
  docs << in.rdbuf();
  std::istringstream listing(describe_keys());
  for (std::string line; std::getline(listing, line);)
    for (const std::string& name : variant_names(line))
      expect_contains(docs.str(), std::string("`").append(name) + '`');
}

}  // namespace
}  // namespace isph
