// Rigid bodies in 3D (issue "Bodies in three dimensions"), on whole steps of isph::Simulation<3> and of the
// isph command at a coarse resolution: a sphere denser than the fluid settles straight down a closed box
// (its path and spin stay on the axis by symmetry, to the noise of the lattice), its particles move as one
// rigid body, and its orientation stays a unit quaternion; a held sphere stays put; a prescribed one turns as
// its expressions say; the outputs carry the 3D columns (history.csv, bodies.csv, summary.json); the bodies'
// surfaces beside the snapshots open in VTK and lie where the bodies are.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "isph/cases/case_file.hpp"
#include "isph/stepping/body_outlines.hpp"
#include "isph/stepping/simulation.hpp"
#include "run_support.hpp"

namespace isph {
namespace {

// A closed 2 x 2.5 x 2 box at d/dx = 8 with one sphere of diameter 1 (or another shape) near its top, gravity
// along -y.
std::string box_case(const std::string& body_keys, const std::string& shape = "sphere") {
  return "[domain]\ndimension = 3\nwidth = 2.0\nheight = 2.5\ndepth = 2.0\n[forcing]\ngravity = [0.0, -1.0, 0.0]\n"
         "[fluid]\nreynolds = 20.0\n[numerics]\nresolution = 8\nlayout = \"lattice\"\n"
         "[output]\nsnapshot_interval = 0\nplots = false\n[[bodies]]\nshape = \"" + shape +
         "\"\ncenter = [1.0, 1.5, 1.0]\n" + body_keys;
}
Model<3> box_with(const std::string& body_keys, const std::string& shape = "sphere") {
  return read_case_string<3>(box_case(body_keys, shape), {}, "box");
}

double quaternion_norm(const Quaternion& q) { return std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z); }

TEST(Bodies3d, ADenseSphereSettlesStraightDownAsOneRigidBody) {
  Simulation<3> sim(box_with("density_ratio = 1.5\n"));
  const BodyState<3> start = sim.bodies()[0].state;
  const auto& members = sim.bodies()[0].members;
  ASSERT_GT(members.size(), 200u);  // 4/3 pi (d/2)^3 / dx^3 = 268
  for (int s = 0; s < 30; ++s) sim.advance();
  const BodyState<3> end = sim.bodies()[0].state;
  // It falls, and only along y: x, z and the spin are the lattice's noise about the symmetric motion.
  EXPECT_LT(end.velocity.y, -0.05);
  EXPECT_LT(end.centre.y, start.centre.y - 0.005);
  EXPECT_LT(std::abs(end.velocity.x) + std::abs(end.velocity.z), 0.02 * std::abs(end.velocity.y));
  EXPECT_LT(norm(end.omega), 0.05 * std::abs(end.velocity.y));
  EXPECT_NEAR(quaternion_norm(end.orientation), 1.0, 1e-12);
  // Rigid: every solid particle sits at the body's centre plus its turned reference offset, and moves with
  // U + omega x s.
  const auto& p = sim.particles();
  for (auto j : sim.bodies()[0].members) {
    const Vec3 s = p.position[j] - end.centre;
    EXPECT_NEAR(norm(s - to_world(p.body_offset[j], end.orientation)), 0.0, 1e-12);
    EXPECT_NEAR(norm(p.velocity[j] - (end.velocity + cross(end.omega, s))), 0.0, 1e-12);
  }
}

TEST(Bodies3d, AHeldSphereStaysAndAPrescribedOneTurnsAsItsExpressionsSay) {
  Simulation<3> fixed(box_with("density_ratio = 2.0\nmotion = \"fixed\"\n"));
  const BodyState<3> start = fixed.bodies()[0].state;
  for (int s = 0; s < 5; ++s) fixed.advance();
  EXPECT_EQ(fixed.bodies()[0].state.centre.y, start.centre.y);
  EXPECT_EQ(norm(fixed.bodies()[0].state.velocity), 0.0);

  Simulation<3> turning(box_with(
      "density_ratio = 1.0\nmotion = \"prescribed\"\nvelocity = [\"0\", \"0\", \"0\"]\n"
      "angular_velocity = [\"0\", \"0.5\", \"0\"]\n"));
  for (int s = 0; s < 10; ++s) turning.advance();
  const BodyState<3> b = turning.bodies()[0].state;
  const Quaternion exact = Quaternion::about({0.0, 1.0, 0.0}, 0.5 * turning.time());
  EXPECT_NEAR(b.orientation.w, exact.w, 1e-12);
  EXPECT_NEAR(b.orientation.y, exact.y, 1e-12);
  EXPECT_NEAR(b.omega.y, 0.5, 1e-15);
  // The fluid resists the spin: the torque about y opposes it.
  EXPECT_LT(turning.loads()[0].torque.y, 0.0);
}

TEST(Bodies3d, TheOutputsCarryTheThreeDimensionalColumns) {
  runs::TempDir dir("bodies3d");
  const auto case_file = dir.path() / "sphere.toml";
  runs::write_file(case_file, box_case("density_ratio = 1.5\n"));
  const auto r = runs::run_isph(runs::quiet_run_args(case_file, dir.path() / "out", {"numerics.end_time=0.05"}),
                                dir.path());
  ASSERT_EQ(r.exit_code, 0) << r;
  const runs::Csv history = runs::read_csv(dir.path() / "out" / "history.csv");
  for (const char* column : {"x0", "y0", "z0", "u0", "v0", "w0", "omega_x0", "omega_y0", "omega_z0", "qw0", "qx0",
                             "qy0", "qz0", "fx0", "fy0", "fz0", "tx0", "ty0", "tz0"})
    EXPECT_GE(history.column(column), 0) << column;
  ASSERT_FALSE(history.rows.empty());
  EXPECT_NEAR(std::stod(history.rows.back()[history.column("qw0")]), 1.0, 1e-3);
  const runs::Csv bodies = runs::read_csv(dir.path() / "out" / "bodies.csv");
  EXPECT_EQ(bodies.header.size(), 2u + 19u);
  const std::string summary = runs::read_file(dir.path() / "out" / "summary.json");
  auto array_of = [&](const std::string& key) {  // the numbers of "key":[...] in summary.json
    const auto at = summary.find("\"" + key + "\":[");
    if (at == std::string::npos) return std::vector<std::string>{};
    const auto open = summary.find('[', at), close = summary.find(']', at);
    return runs::split(summary.substr(open + 1, close - open - 1), ',');
  };
  EXPECT_EQ(array_of("final_orientation").size(), 4u) << summary;  // the quaternion w, x, y, z
  EXPECT_EQ(array_of("final_omega").size(), 3u) << summary;
  EXPECT_EQ(array_of("mean_torque").size(), 3u) << summary;
  EXPECT_NE(r.out.find("body 0 (sphere"), std::string::npos) << r.out;
}

// The surfaces beside the snapshots as ParaView opens them (surfaces.pvd, one .vtp a snapshot, read by VTK's
// own reader): the sphere's mesh at spacing dx as triangles of body 0, every vertex one radius from the
// centre the sphere has at that snapshot's time (the case's at t = 0, history.csv's after its fall began).
TEST(Bodies3d, TheSurfacesBesideTheSnapshotsLieOnTheSphereWhereItIs) {
  runs::TempDir dir("surfaces3d");
  const auto case_file = dir.path() / "sphere.toml";
  runs::write_file(case_file, box_case("density_ratio = 1.5\n"));
  const auto out = dir.path() / "out";
  const auto r = runs::run_isph(
      runs::quiet_run_args(case_file, out, {"numerics.end_time=0.05", "output.snapshot_interval=0.05"}, true),
      dir.path());
  ASSERT_EQ(r.exit_code, 0) << r;
  EXPECT_FALSE(runs::fs::exists(out / "outlines.pvd")) << "outlines are 2D";

  // The series: one .vtp per particle snapshot, at the same times.
  const std::regex entry_re("timestep=\"([^\"]+)\" part=\"0\" file=\"([^\"]+)\"");
  auto entries = [&](const std::string& pvd) {
    std::vector<std::pair<double, std::string>> found;
    for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), entry_re); it != std::sregex_iterator(); ++it)
      found.emplace_back(std::stod((*it)[1].str()), (*it)[2].str());
    return found;
  };
  const auto surfaces = entries(runs::read_file(out / "surfaces.pvd"));
  const auto particles = entries(runs::read_file(out / "particles.pvd"));
  ASSERT_EQ(surfaces.size(), 2u) << runs::read_file(out / "surfaces.pvd");
  ASSERT_EQ(particles.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(surfaces[k].first, particles[k].first);
    EXPECT_EQ(surfaces[k].second, "snapshots/surfaces_0000" + std::to_string(k) + ".vtp");
  }
  EXPECT_EQ(surfaces[0].first, 0.0);
  EXPECT_GE(surfaces[1].first, 0.05 - 1e-9);

  // The centre at each snapshot, as written (full precision): the case's, then history.csv's row at t.
  const runs::Csv history = runs::read_csv(out / "history.csv");
  const int t_column = history.column("t"), x_column = history.column("x0");
  ASSERT_GE(t_column, 0);
  ASSERT_GE(x_column, 0);
  std::vector<std::string> centres[2] = {{"1.0", "1.5", "1.0"}, {}};
  for (const auto& row : history.rows)
    if (std::abs(std::stod(row[t_column]) - surfaces[1].first) < 1e-8)
      centres[1] = {row[x_column], row[history.column("y0")], row[history.column("z0")]};
  ASSERT_EQ(centres[1].size(), 3u) << "no row of history.csv at t = " << surfaces[1].first;
  EXPECT_LT(std::stod(centres[1][1]), 1.5 - 1e-4) << "the sphere has fallen: the check tells the frames apart";

  const Solid::Mesh mesh = Solid::sphere(1.0).surface(1.0 / 8.0);
  for (std::size_t k = 0; k < 2; ++k) {
    const auto report_file = dir.path() / ("vtk_" + std::to_string(k) + ".txt");
    std::vector<std::string> args = {"--centre"};
    args.insert(args.end(), centres[k].begin(), centres[k].end());
    ASSERT_TRUE(runs::open_with_vtk(out / surfaces[k].second, report_file, args))
        << "VTK's reader (python3-vtk9, installed by tools/install-deps.sh) failed:\n"
        << runs::read_file(report_file);
    const std::string text = runs::read_file(report_file);
    const auto report = runs::vtk_report(text);
    const std::string vertices = std::to_string(mesh.vertices.size()),
                      triangles = std::to_string(mesh.triangles.size());
    ASSERT_EQ(report.count("points"), 1u) << text;
    EXPECT_EQ(report.find("points")->second, (std::vector<std::string>{vertices, triangles})) << text;
    EXPECT_EQ(report.find("polys")->second, (std::vector<std::string>{triangles, "0"})) << text;
    EXPECT_EQ(report.find("triangles")->second, (std::vector<std::string>{triangles})) << text;
    bool body = false;
    for (auto [it, end] = report.equal_range("cell_array"); it != end; ++it)
      if (it->second.at(0) == "body") {
        body = true;
        EXPECT_EQ(it->second.at(1), "1") << text;
        EXPECT_EQ(std::stod(it->second.at(2)), 0.0) << "every triangle is body 0's\n" << text;
      }
    EXPECT_TRUE(body) << text;
    ASSERT_EQ(report.count("distance"), 1u) << text;
    for (const std::string& d : report.find("distance")->second)
      EXPECT_NEAR(std::stod(d), 0.5, 1e-6) << "the vertices' distances from the centre\n" << text;
    EXPECT_NEAR(std::stod(report.find("time")->second.at(0)), surfaces[k].first, 1e-9) << text;
  }
}

// The surfaces in the world frame, turned: every vertex of a turning ellipsoid's surface is its centre plus
// the body-frame vertex rotated by the orientation that its prescribed spin (0.5 about y) gives by then.
TEST(Bodies3d, ASurfaceMovesAndTurnsWithItsBody) {
  Simulation<3> sim(box_with(
      "semi_axes = [0.5, 0.3, 0.25]\ndensity_ratio = 1.0\nmotion = \"prescribed\"\n"
      "velocity = [\"0\", \"-0.2\", \"0\"]\nangular_velocity = [\"0\", \"0.5\", \"0\"]\n",
      "ellipsoid"));
  const BodyFigures<3> figures(sim);
  for (int s = 0; s < 5; ++s) sim.advance();
  const Vec3 centre = sim.bodies()[0].state.centre;
  EXPECT_LT(centre.y, 1.5 - 1e-3);
  const Quaternion turn = Quaternion::about({0.0, 1.0, 0.0}, 0.5 * sim.time());
  const Solid::Mesh reference = Solid::ellipsoid({0.5, 0.3, 0.25}).surface(1.0 / 8.0);
  const std::vector<Solid::Mesh> placed = figures.placed(sim);
  ASSERT_EQ(placed.size(), 1u);
  ASSERT_EQ(placed[0].vertices.size(), reference.vertices.size());
  EXPECT_EQ(placed[0].triangles, reference.triangles);
  double moved_most = 0.0;  // by the turn alone
  for (std::size_t i = 0; i < reference.vertices.size(); ++i) {
    const Vec3 p = placed[0].vertices[i], v = reference.vertices[i];
    EXPECT_NEAR(norm(p - (centre + rotate(v, turn))), 0.0, 1e-12) << "vertex " << i;
    moved_most = std::max(moved_most, norm(p - (centre + v)));
  }
  EXPECT_GT(moved_most, 0.5 * 0.5 * sim.time() * 0.5) << "the surface turned with the body";
}

}  // namespace
}  // namespace isph
