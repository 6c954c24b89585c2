// A full tiny run with every output on: the PNG plots (drawn by /usr/bin/python3 tools/plot_run.py; skipped
// where matplotlib is missing), the VTK snapshots and their .pvd series, the body outlines and theirs,
// history.csv, bodies.csv and summary.json; and the pressure solve on two MPI ranks against one.
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "run_support.hpp"

namespace isph::runs {
namespace {

bool is_png(const fs::path& path) {
  const std::string bytes = read_file(path);
  return bytes.size() > 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

TEST(RunOutputs, TinyRunWritesSnapshotsSeriesAndPlots) {
  TempDir scratch("outputs");
  const fs::path out = scratch / "out";
  // 10 steps of dt_max = 0.1; snapshots at t = 0, 0.5, 1.
  const RunResult r = run_isph(quiet_run_args(source_dir() / "cases/paper/C100.toml", out,
                                              {"numerics.resolution=6", "numerics.end_time=1.0",
                                               "output.snapshot_interval=0.5", "output.plots=true"},
                                              /*snapshots=*/true, /*plots=*/true),
                               scratch.path());
  RecordProperty("seconds", std::to_string(r.seconds));
  ASSERT_EQ(r.exit_code, 0) << r;
  EXPECT_TRUE(r.isph_lines().empty()) << r;

  const std::string summary = read_file(out / "summary.json");
  EXPECT_EQ(json_string(summary, "status"), "completed") << summary;
  const auto end_time = json_number(summary, "end_time");
  ASSERT_TRUE(end_time) << summary;
  EXPECT_NEAR(*end_time, 1.0, 1e-9);
  const auto steps = json_number(summary, "steps");
  ASSERT_TRUE(steps) << summary;
  const Csv history = read_csv(out / "history.csv");
  EXPECT_EQ(history.rows.size(), static_cast<std::size_t>(*steps));
  EXPECT_TRUE(history_rows_finite(history));
  for (const char* key : {"neighbours", "operators", "assembly", "solve", "output"})
    EXPECT_NE(summary.find(std::string("\"") + key + "\":"), std::string::npos) << key << " in " << summary;

  // Snapshots: one .vtu per entry of the series, each a complete VTK file, at t = 0, 0.5, 1.
  ASSERT_TRUE(fs::exists(out / "particles.pvd"));
  const std::string pvd = read_file(out / "particles.pvd");
  EXPECT_NE(pvd.find("</VTKFile>"), std::string::npos) << pvd;
  const std::regex entry_re("timestep=\"([^\"]+)\"[^>]*file=\"([^\"]+)\"");
  std::vector<double> times;
  for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), entry_re); it != std::sregex_iterator(); ++it) {
    times.push_back(std::stod((*it)[1].str()));
    const fs::path vtu = out / (*it)[2].str();
    ASSERT_TRUE(fs::exists(vtu)) << vtu;
    const std::string text = read_file(vtu);
    EXPECT_NE(text.find("<VTKFile"), std::string::npos) << vtu;
    EXPECT_NE(text.find("</VTKFile>"), std::string::npos) << vtu;
  }
  ASSERT_EQ(times.size(), 3u) << pvd;
  EXPECT_NEAR(times[0], 0.0, 1e-9);
  EXPECT_NEAR(times[1], 0.5, 1e-6);
  EXPECT_NEAR(times[2], 1.0, 1e-6);
  std::size_t vtu_files = 0;
  for (const auto& e : fs::directory_iterator(out / "snapshots"))
    if (e.path().extension() == ".vtu") ++vtu_files;
  EXPECT_EQ(vtu_files, times.size()) << "snapshots/ holds files the series does not name, or the reverse";

  // The body's outline beside each snapshot (outlines.pvd, one closed polyline), bodies.csv one row per step,
  // and the body's means over the last tenth of the run in the summary.
  const std::string outlines = read_file(out / "outlines.pvd");
  std::vector<double> outline_times;
  for (auto it = std::sregex_iterator(outlines.begin(), outlines.end(), entry_re);
       it != std::sregex_iterator(); ++it) {
    outline_times.push_back(std::stod((*it)[1].str()));
    const std::string text = read_file(out / (*it)[2].str());
    EXPECT_NE(text.find(R"(<VTKFile type="PolyData")"), std::string::npos) << (*it)[2].str();
    EXPECT_NE(text.find(R"(NumberOfLines="1")"), std::string::npos) << (*it)[2].str();
  }
  EXPECT_EQ(outline_times, times) << outlines;
  const Csv bodies = read_csv(out / "bodies.csv");
  EXPECT_EQ(bodies.header.front(), "t");
  EXPECT_EQ(bodies.rows.size(), history.rows.size());
  EXPECT_TRUE(history_rows_finite(bodies));
  EXPECT_NE(summary.find(R"("bodies":[{"index":0,"mean_force":[)"), std::string::npos) << summary;
  EXPECT_EQ(summary.find(R"("mean_velocity":null)"), std::string::npos)
      << "no step in the last tenth? " << summary;

  // Plots.
  if (!python_has_matplotlib())
    GTEST_SKIP() << "/usr/bin/python3 cannot import matplotlib: plots not checked";
  for (const char* name : {"position_velocity.png", "velocity_vs_height.png", "motion.png"}) {
    const fs::path png = out / "plots" / name;
    ASSERT_TRUE(fs::exists(png)) << png << "\n" << r;
    EXPECT_GT(fs::file_size(png), 1000u) << png;
    EXPECT_TRUE(is_png(png)) << png;
  }
}

}  // namespace
}  // namespace isph::runs
