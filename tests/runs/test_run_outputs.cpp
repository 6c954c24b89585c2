// A full tiny run with every output on: the PNG plots (drawn by /usr/bin/python3 tools/plot_run.py; skipped
// where matplotlib is missing), the VTK snapshots and their .pvd series, history.csv and summary.json.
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

  // Plots.
  if (!python_has_matplotlib()) GTEST_SKIP() << "/usr/bin/python3 cannot import matplotlib: plots not checked";
  for (const char* name : {"position_velocity.png", "velocity_vs_height.png"}) {
    const fs::path png = out / "plots" / name;
    ASSERT_TRUE(fs::exists(png)) << png << "\n" << r;
    EXPECT_GT(fs::file_size(png), 1000u) << png;
    EXPECT_TRUE(is_png(png)) << png;
  }
}

}  // namespace
}  // namespace isph::runs
