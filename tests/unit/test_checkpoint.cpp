// Checkpoint files (restart/checkpoint_file.hpp): what is written is read back to the bit, and every kind of
// damaged or foreign file is refused with a message that says which; the CSV files a resumed run continues
// are cut back to where the checkpoint stood.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include "isph/cases/case_file.hpp"
#include "isph/core/errors.hpp"
#include "isph/output/csv_file.hpp"
#include "isph/restart/checkpoint_file.hpp"
#include "isph/stepping/simulation.hpp"

namespace isph {
namespace {

namespace fs = std::filesystem;

class CheckpointFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("isph_checkpoint_" + std::to_string(std::random_device{}()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A checkpoint of a real state: a disk in a closed box after a few steps, with the AMG solver's memory.
  static Checkpoint<2> sample() {
    const Model<2> c = read_case_string(
        "[domain]\nwidth = 2.0\nheight = 3.0\n[fluid]\nreynolds = 20.0\n[[bodies]]\ncenter = [1.0, 1.5]\n"
        "density_ratio = 1.5\n[numerics]\nresolution = 6\nend_time = 1\n",
        {}, "sample");
    Simulation<2> sim(c);
    for (int k = 0; k < 3; ++k) sim.advance();
    Checkpoint<2> k;
    k.case_of = {c.name, model_listing(c), {"numerics.resolution=6", "output.plots=false"}};
    k.state = sim.state();
    k.solver = *sim.solver_memory();
    k.progress.next_snapshot = 1.25;
    k.progress.crossing.t = 0.5;
    k.progress.snapshot_times = {0.0, 0.5, 1.0};
    k.progress.start_centre = {1.0, 1.5};
    k.progress.history_bytes = 1234;
    return k;
  }

  std::string bytes_of(const fs::path& p) const {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
  }
  void write_bytes(const fs::path& p, const std::string& b) const { std::ofstream(p, std::ios::binary) << b; }

  // The message with which the file is refused ("" if it is not).
  static std::string refusal(const fs::path& p) {
    try {
      read_checkpoint(p);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_;
};

TEST_F(CheckpointFile, WhatIsWrittenIsReadBackToTheBit) {
  const Checkpoint k = sample();
  ASSERT_GT(k.solver.hierarchy_matrix.rows(), 0) << "the AMG solver keeps the matrix of its hierarchy";
  const fs::path file = dir_ / "k.h5";
  write_checkpoint(file, k.case_of, k.state, &k.solver, k.progress);
  EXPECT_FALSE(fs::exists(dir_ / "k.h5.tmp"));
  const Checkpoint r = read_checkpoint(file);
  EXPECT_EQ(r.case_of.name, k.case_of.name);
  EXPECT_EQ(r.case_of.listing, k.case_of.listing);
  EXPECT_EQ(r.case_of.overrides, k.case_of.overrides);
  EXPECT_EQ(r.state.time, k.state.time);
  EXPECT_EQ(r.state.step, k.state.step);
  EXPECT_EQ(r.state.pinned_id, k.state.pinned_id);
  const auto& a = k.state.particles;
  const auto& b = r.state.particles;
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(0, std::memcmp(a.position.data(), b.position.data(), a.size() * sizeof(Vec2)));
  EXPECT_EQ(0, std::memcmp(a.velocity.data(), b.velocity.data(), a.size() * sizeof(Vec2)));
  EXPECT_EQ(0, std::memcmp(a.body_offset.data(), b.body_offset.data(), a.size() * sizeof(Vec2)));
  EXPECT_EQ(a.pressure, b.pressure);
  EXPECT_EQ(a.density, b.density);
  EXPECT_EQ(a.phase, b.phase);
  EXPECT_EQ(a.id, b.id);
  ASSERT_EQ(r.state.bodies.size(), 1u);
  EXPECT_EQ(r.state.bodies[0].state.centre.y, k.state.bodies[0].state.centre.y);
  EXPECT_EQ(r.state.bodies[0].state.omega, k.state.bodies[0].state.omega);
  EXPECT_EQ(r.solver.hierarchy_matrix.row_start, k.solver.hierarchy_matrix.row_start);
  EXPECT_EQ(r.solver.hierarchy_matrix.column, k.solver.hierarchy_matrix.column);
  EXPECT_EQ(r.solver.hierarchy_matrix.value, k.solver.hierarchy_matrix.value);
  EXPECT_EQ(r.solver.solves_on_hierarchy, k.solver.solves_on_hierarchy);
  EXPECT_EQ(r.progress.next_snapshot, 1.25);
  EXPECT_EQ(r.progress.crossing.t, std::optional<double>(0.5));
  EXPECT_FALSE(r.progress.crossing.v.has_value());
  EXPECT_EQ(r.progress.snapshot_times, k.progress.snapshot_times);
  EXPECT_EQ(r.progress.history_bytes, 1234);
}

TEST_F(CheckpointFile, EveryDamagedOrForeignFileIsRefusedSayingWhy) {
  const fs::path good = dir_ / "good.h5";
  const Checkpoint k = sample();
  write_checkpoint(good, k.case_of, k.state, &k.solver, k.progress);
  const std::string bytes = bytes_of(good);

  write_bytes(dir_ / "truncated.h5", bytes.substr(0, bytes.size() / 2));
  EXPECT_NE(refusal(dir_ / "truncated.h5").find("truncated"), std::string::npos) << refusal(dir_ / "truncated.h5");

  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  write_bytes(dir_ / "corrupt.h5", flipped);
  EXPECT_NE(refusal(dir_ / "corrupt.h5").find("corrupt"), std::string::npos) << refusal(dir_ / "corrupt.h5");

  std::string other_version = bytes;
  const std::string this_format = "format " + std::to_string(checkpoint_format);
  ASSERT_NE(other_version.find(this_format), std::string::npos);
  other_version.replace(other_version.find(this_format), this_format.size(), "format 7");
  write_bytes(dir_ / "version.h5", other_version);
  EXPECT_NE(refusal(dir_ / "version.h5").find("format version 7"), std::string::npos)
      << refusal(dir_ / "version.h5");

  write_bytes(dir_ / "text.h5", "[domain]\nwidth = 8\n");
  EXPECT_NE(refusal(dir_ / "text.h5").find("not an isph checkpoint"), std::string::npos);

  EXPECT_NE(refusal(dir_ / "missing.h5").find("cannot be opened"), std::string::npos);
  EXPECT_EQ(refusal(good), "");
}

// The AMG solver's memory: a solver restored from it solves the next system to the same bits as the solver
// it was taken from, where a fresh hierarchy on that system does not.
TEST(SolverMemory, ARestoredSolverSolvesToTheBitsOfTheOneItWasTakenFrom) {
  const Model<2> c = read_case_string(
      "[domain]\nwidth = 2.0\nheight = 3.0\n[fluid]\nreynolds = 20.0\n[[bodies]]\ncenter = [1.0, 1.5]\n"
      "density_ratio = 1.5\n[numerics]\nresolution = 8\nend_time = 1\n",
      {}, "systems");
  Simulation<2> sim(c);
  sim.advance();
  const CsrMatrix first = sim.pressure_system().matrix();
  const Vector first_rhs = sim.pressure_source();
  for (int k = 0; k < 4; ++k) sim.advance();
  const CsrMatrix later = sim.pressure_system().matrix();
  const Vector later_rhs = sim.pressure_source();

  auto solver = [] { return make_linear_solver(LinearSolverKind::bicgstab_amg, 1e-8, 500, 20); };
  const auto original = solver();
  Vector x = Vector::Zero(first_rhs.size());
  original->solve(first, first_rhs, x);
  const SolverMemory memory = *original->memory();
  ASSERT_EQ(memory.hierarchy_matrix.value, first.value);
  EXPECT_EQ(memory.solves_on_hierarchy, 1);

  const auto restored = solver();
  restored->restore(memory);
  Vector expected = x, got = x, fresh = x;
  original->solve(later, later_rhs, expected);
  restored->solve(later, later_rhs, got);
  EXPECT_EQ(0, std::memcmp(expected.data(), got.data(), sizeof(double) * expected.size()));
  solver()->solve(later, later_rhs, fresh);
  EXPECT_NE(0, std::memcmp(expected.data(), fresh.data(), sizeof(double) * expected.size()))
      << "a hierarchy built on the later matrix gives other bits: the memory is what makes them equal";
}

TEST(CsvFileResume, IsCutBackToTheCheckpointAndContinued) {
  const fs::path file = fs::temp_directory_path() / ("isph_csv_" + std::to_string(std::random_device{}()));
  std::uintmax_t at = 0;
  {
    CsvFile csv(file, "history", "step,t");
    csv.write("1,0.1\n");
    at = csv.size();
    csv.write("2,0.2\n3,0.3\n");  // rows after the checkpoint
  }
  {
    CsvFile csv(file, "history", "step,t", at);
    csv.write("2,0.25\n");
  }
  std::ifstream in(file);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "step,t\n1,0.1\n2,0.25\n");
  EXPECT_THROW(CsvFile(file, "history", "step,x", at), std::runtime_error) << "another file's header";
  EXPECT_THROW(CsvFile(file, "history", "step,t", 1000), std::runtime_error) << "shorter than the checkpoint saw";
  fs::remove(file);
}

}  // namespace
}  // namespace isph
