// What a run prints at its end speaks the case's language: a channel case in SI units prints no y = 6
// crossing but each body's motion, means and particle Reynolds number (checked against history.csv) in its
// units, and its plots carry the units in their labels; the paper's C100 prints the lines it printed before
// (tests/runs/expected/c100_summary.txt, from the build before output.crossing_height); a fluid alone
// prints its kinetic energy; a crossing height outside the box is refused naming the key.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "run_support.hpp"

namespace isph::runs {
namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

double cell(const Csv& csv, std::size_t row, const std::string& column) {
  const int c = csv.column(column);
  EXPECT_GE(c, 0) << column;
  return c < 0 ? std::nan("") : std::stod(csv.rows[row][static_cast<std::size_t>(c)]);
}

// The number after `prefix` on the first line of `text` that has it.
std::optional<double> number_after(const std::string& text, const std::string& prefix) {
  const auto at = text.find(prefix);
  if (at == std::string::npos) return std::nullopt;
  return std::stod(text.substr(at + prefix.size()));
}

TEST(RunSummary, ChannelCaseInSiUnitsPrintsItsBodiesAndReynoldsNumber) {
  TempDir scratch("channel");
  const fs::path out = scratch / "out";
  // 0.03 s is about 3 L/U: some 30 steps at d/dx = 8.
  std::vector<std::string> args =
      quiet_run_args(source_dir() / "cases/examples/channel_settling.toml", out,
                     {"numerics.resolution=8", "numerics.end_time=0.03"}, /*snapshots=*/false, /*plots=*/true);
  args.insert(args.end(), {"--threads", "1"});
  const RunResult r = run_isph(args, scratch.path());
  ASSERT_EQ(r.exit_code, 0) << r;
  EXPECT_EQ(r.out.find("y = 6"), std::string::npos) << r;
  EXPECT_EQ(r.out.find("before y = 1"), std::string::npos) << r;
  EXPECT_NE(r.out.find("body 0 (disk, D = 1 L):"), std::string::npos) << r;
  EXPECT_NE(r.out.find("in SI units: D = 0.001 m"), std::string::npos) << r;
  EXPECT_NE(r.out.find(" m/s"), std::string::npos) << r;

  // Re_p from the history: the dt-weighted mean velocity over t >= 0.9 end_time, |U| D Re with D = 1 (L = d).
  const std::string summary = read_file(out / "summary.json");
  EXPECT_EQ(json_raw(summary, "t_at_y6"), "null") << summary;
  const auto end_time = json_number(summary, "end_time");
  const auto reynolds = json_number(summary, "reynolds");
  ASSERT_TRUE(end_time && reynolds) << summary;
  const Csv history = read_csv(out / "history.csv");
  ASSERT_GT(history.rows.size(), 10u);
  double weight = 0.0, u = 0.0, v = 0.0;
  for (std::size_t k = 0; k < history.rows.size(); ++k) {
    if (cell(history, k, "t") < 0.9 * *end_time - 1e-9) continue;
    const double dt = cell(history, k, "dt");
    weight += dt;
    u += dt * cell(history, k, "u0");
    v += dt * cell(history, k, "v0");
  }
  ASSERT_GT(weight, 0.0);
  const double expected = std::hypot(u / weight, v / weight) * 1.0 * *reynolds;
  const auto printed = number_after(r.out, "Re_p = |U_mean| D / nu = ");
  ASSERT_TRUE(printed) << r;
  EXPECT_GT(expected, 0.1);  // the disk has started to settle
  EXPECT_NEAR(*printed / expected, 1.0, 1e-4) << r;

  // The plots of a case in physical units: its path, velocity and spin in m, s, m/s, 1/s; not the paper's.
  const std::string labels = read_file(out / "plots/labels.json");
  for (const char* label : {"\"x [m]\"", "\"y [m]\"", "\"t [s]\"", "\"velocity [m/s]\"", "[1/s]\""})
    EXPECT_NE(labels.find(label), std::string::npos) << label << " not in " << labels;
  EXPECT_EQ(labels.find("position_velocity.png"), std::string::npos) << labels;
  EXPECT_TRUE(fs::exists(out / "plots/motion.png"));
}

// The lines of C100's summary that the build before output.crossing_height printed, all but the wall time
// and the output folder; the per-body lines it prints since come after them.
TEST(RunSummary, PaperCaseC100PrintsWhatItPrintedBefore) {
  TempDir scratch("c100");
  std::vector<std::string> args = quiet_run_args(source_dir() / "cases/paper/C100.toml", scratch / "out",
                                                 {"numerics.resolution=8", "numerics.end_time=2"});
  args.insert(args.end(), {"--threads", "1"});
  const RunResult r = run_isph(args, scratch.path());
  ASSERT_EQ(r.exit_code, 0) << r;
  std::vector<std::string> old_lines;
  bool in_bodies = false;
  for (const std::string& line : lines_of(r.out)) {
    if (line.rfind("  the bodies at t = ", 0) == 0) in_bodies = true;
    else if (in_bodies && line.rfind("  body ", 0) != 0 && line.rfind("    ", 0) != 0) in_bodies = false;
    if (in_bodies || line.rfind("  wall time ", 0) == 0 || line.rfind("  output in ", 0) == 0) continue;
    old_lines.push_back(line);
  }
  EXPECT_EQ(old_lines, lines_of(read_file(source_dir() / "tests/runs/expected/c100_summary.txt"))) << r;
  EXPECT_NE(r.out.find("Re_p = |U_mean| D / nu = "), std::string::npos) << r;
}

TEST(RunSummary, FluidAlonePrintsItsKineticEnergy) {
  TempDir scratch("fluid");
  const fs::path out = scratch / "out";
  const RunResult r = run_isph(quiet_run_args(source_dir() / "cases/verification/taylor_green.toml", out,
                                              {"numerics.resolution=16", "numerics.max_steps=5"}),
                               scratch.path());
  ASSERT_EQ(r.exit_code, 0) << r;
  const Csv history = read_csv(out / "history.csv");
  ASSERT_EQ(history.rows.size(), 5u);
  const auto energy = number_after(r.out, "kinetic energy ");
  const auto u_max = number_after(r.out, "u_max ");
  ASSERT_TRUE(energy && u_max) << r;
  EXPECT_NEAR(*energy, cell(history, 4, "kinetic_energy"), 1e-4 * std::abs(*energy)) << r;
  EXPECT_NEAR(*u_max, cell(history, 4, "u_max"), 1e-4 * *u_max) << r;
}

TEST(RunSummary, CrossingHeightOutsideTheBoxIsRefused) {
  TempDir scratch("crossing");
  for (const char* value : {"output.crossing_height=-1", "output.crossing_height=24.5"}) {
    const RunResult r = run_isph({"check", (source_dir() / "cases/paper/C100.toml").string(), "--set", value},
                                 scratch.path());
    EXPECT_EQ(r.exit_code, 2) << r;
    EXPECT_NE(r.err.find("output.crossing_height"), std::string::npos) << r;
  }
}

}  // namespace
}  // namespace isph::runs
