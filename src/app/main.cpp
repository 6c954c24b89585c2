// The isph command line: isph run CASE [--out DIR] [--set K=V]... [--threads N] | isph check CASE |
// isph resume DIR [--set K=V]... [--threads N] [--checkpoint FILE].
// Nothing physical lives here: it reads a case, hands it to the library and maps errors to exit codes
// (2: bad input, 3: numerical failure, 128 + N: stopped by signal N after writing a checkpoint).
#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <variant>

#include "isph/cases/case_file.hpp"
#include "isph/core/errors.hpp"
#include "isph/core/stop_request.hpp"
#ifdef ISPH_HAVE_DISTRIBUTION
#include "isph/distribution/mpi_exchange.hpp"
#endif
#include "isph/output/body_means.hpp"
#include "isph/output/output_directory.hpp"
#include "isph/restart/resume.hpp"
#include "isph/run/run.hpp"
#include "isph/stepping/run_size.hpp"

namespace {

constexpr int exit_input = isph::exit_status_input, exit_numerical = isph::exit_status_numerical;

std::string optional_number(const std::optional<double>& v, const char* format) {
  return v ? fmt::format(fmt::runtime(format), *v) : std::string("never");
}

std::string pair(isph::Vec2 v) { return fmt::format("[{:.5g}, {:.5g}]", v.x, v.y); }
std::string pair(isph::Vec3 v) { return fmt::format("[{:.5g}, {:.5g}, {:.5g}]", v.x, v.y, v.z); }
std::string pair(double v) { return fmt::format("{:.5g}", v); }  // a spin or torque in 2D

constexpr std::size_t bodies_shown = 5;  // the summary's lines cover the first few; summary.json has them all

// The paper's observable (output.crossing_height), as the paper's cases have always printed it.
void print_crossing(const isph::RunSummary<2>& s, double height) {
  fmt::print("  t at y = {:g}:   {}\n  u_y at y = {:g}: {}\n", height, optional_number(s.t_at_crossing, "{:.4f}"),
             height, optional_number(s.uy_at_crossing, "{:.4f}"));
  fmt::print("  max |x - x0| before y = 1: {:.4f}; mean driving force (1 - 1/rho) over the solid: {:.4f}\n",
             s.max_lateral_drift, s.driving_force_mean);
}

// One body's motion at the end and over the means' window, in the units named by u.
template <int D>
void print_motion(const isph::BodySummary<D>& b, const isph::UnitNames& u, const char* indent) {
  fmt::print("{}final centre {} {}, velocity {} {}, omega {} {}\n", indent, pair(b.final_centre), u.length,
             pair(b.final_velocity), u.velocity, pair(b.final_omega), u.rate);
  if (const auto& m = b.means)
    fmt::print("{}mean velocity {} {} (|U| = {:.5g}), omega {} {}, force {} {}, torque {} {}\n", indent,
               pair(m->velocity), u.velocity, norm(m->velocity), pair(m->omega), u.rate, pair(m->force), u.force,
               pair(m->torque), u.torque);
}

template <int D>
void print_body(const isph::RunSummary<D>& s, const isph::Model<D>& c, std::size_t k) {
  const isph::BodySummary<D>& b = s.bodies[k];
  fmt::print("  body {} ({}, D = {:.5g} L):\n", k, isph::name_of(isph::BodyGeometry<D>::names, c.bodies[k].shape),
             b.diameter);
  print_motion(b, isph::case_unit_names(D), "    ");
  if (const auto re = b.particle_reynolds(s.reynolds))
    fmt::print("    Re_p = |U_mean| D / nu = {:.5g}\n", *re);
  if (const auto& p = c.physical) {
    const isph::BodySummary<D> q = isph::in_physical_units(b, *p);
    const isph::UnitNames u = isph::unit_names(p->units, D);
    fmt::print("    in {} units: D = {:.5g} {}\n", isph::name_of(isph::unit_system_names, p->units), q.diameter,
               u.length);
    print_motion(q, u, "      ");
  }
}

template <int D>
void print_bodies(const isph::RunSummary<D>& s, const isph::Model<D>& c) {
  if (!s.bodies.empty() && s.bodies.front().means)
    fmt::print("  the bodies at t = {:.4g}; means over the last tenth, t >= {:.4g}:\n", s.end_time,
               s.means_from);
  else if (!s.bodies.empty())
    fmt::print("  the bodies at t = {:.4g} (no means: the run ended before t = {:.4g}):\n", s.end_time,
               s.means_from);
  for (std::size_t k = 0; k < std::min(s.bodies.size(), bodies_shown); ++k) print_body(s, c, k);
  if (s.bodies.size() > bodies_shown)
    fmt::print("  ... and {} more bodies (summary.json has every body)\n", s.bodies.size() - bodies_shown);
}

// In 2D an energy is per unit depth (rho_f U^2 L^2), in 3D whole (rho_f U^2 L^3).
template <int D>
void print_fluid_alone(const isph::RunSummary<D>& s, const isph::Model<D>& c) {
  fmt::print("  fluid at t = {:.4g}: kinetic energy {:.5g} {}, u_max {:.5g} {}\n", s.end_time, s.kinetic_energy,
             isph::case_unit_names(D).energy, s.u_max, isph::case_unit_names(D).velocity);
  if (const auto& p = c.physical) {
    const isph::UnitNames u = isph::unit_names(p->units, D);
    fmt::print("    in {} units: kinetic energy {:.5g} {}, u_max {:.5g} {}\n",
               isph::name_of(isph::unit_system_names, p->units), s.kinetic_energy * p->torque_scale(D), u.energy,
               s.u_max * p->velocity_scale(), u.velocity);
  }
}

// The bodies' part of the summary of a 2D case: the paper's observables beside the bodies.
void print_body_lines(const isph::RunSummary<2>& s, const isph::Model<2>& c) {
  if (s.crossing_height)
    print_crossing(s, *s.crossing_height);
  else
    fmt::print("  mean driving force (1 - 1/rho) over the first body's solid: {:.4f}\n", s.driving_force_mean);
  double body_area = 0.0;
  for (std::size_t b = 0; b < c.bodies.size(); ++b) body_area += shape_of(c.bodies[b], b).area();
  const double solid_area = static_cast<double>(s.solid_particles) / static_cast<double>(s.particles) *
                            c.domain.width * c.domain.height;  // each particle stands for box area / N
  fmt::print("  solid area (solid share of the box) {:.4f} against the bodies' {:.4f} ({:+.1f} %)\n",
             solid_area, body_area, 100.0 * (solid_area / body_area - 1.0));
  print_bodies(s, c);
}

template <int D>
void print_summary(const isph::RunSummary<D>& s, const isph::Model<D>& c, const std::filesystem::path& dir) {
  fmt::print("case {}{}: {} particles ({} solid), d/dx = {:g}, {} steps to t = {:.3f}\n", s.case_name,
             D == 3 ? " (3D)" : "", s.particles, s.solid_particles, s.resolution, s.steps, s.end_time);
  if (const auto& p = c.physical)
    fmt::print(
        "  Re = {:.6g} from [physical]; scales: length {:.6g}, velocity {:.6g}, time {:.6g}, pressure "
        "{:.6g}\n",
        c.fluid.reynolds, p->length, p->velocity_scale(), p->time_scale(), p->pressure_scale());
  if (c.bodies.empty())
    print_fluid_alone(s, c);
  else if constexpr (D == 2)
    print_body_lines(s, c);
  else
    print_bodies(s, c);
  fmt::print("  wall time {:.1f} s, {:.3g} particle-steps/s, {:.1f} PPE iterations per step\n",
             s.wall_seconds, s.particle_steps_per_second, s.ppe_iterations_mean);
  fmt::print("  output in {}\n", dir.string());
  if (s.status == "interrupted")  // on any number of ranks (docs/decisions.md, "Checkpoints over ranks")
    fmt::print("  stopped by signal {} after a checkpoint; continue with: isph resume {}\n", s.signal, dir.string());
}

// Whether this process prints the run's summary: this process alone, or rank 0 of those mpirun started.
bool first_rank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK", "SLURM_PROCID"})
    if (const char* rank = std::getenv(name)) return std::atoi(rank) == 0;
  return true;
}

// This process's share of a checkpoint it resumes from: the whole, or its rank's where mpirun started several.
isph::CheckpointShare checkpoint_share() {
#ifdef ISPH_HAVE_DISTRIBUTION
  if (isph::started_on_several_ranks()) {
    isph::CheckpointShare share;
    MPI_Comm_rank(MPI_COMM_WORLD, &share.part);
    MPI_Comm_size(MPI_COMM_WORLD, &share.parts);
    return share;
  }
#endif
  return {};
}

// A rank's own error (not the numerical failure or the bad input that every rank meets alike) leaves the
// others waiting in the next exchange: it ends them all, with this status.
int end_every_rank(int status) {
#ifdef ISPH_HAVE_DISTRIBUTION
  if (isph::started_on_several_ranks()) MPI_Abort(MPI_COMM_WORLD, status);
#endif
  return status;
}

// isph check (the case's size against this machine) or isph run, for a case of D dimensions.
// The MPI ranks of this run, and how many of them share this machine (one process: 1 and 1).
std::pair<int, int> ranks_of_run() {
#ifdef ISPH_HAVE_DISTRIBUTION
  if (isph::started_on_several_ranks()) {
    int ranks = 1, here = 1;
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    MPI_Comm local;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &local);
    MPI_Comm_size(local, &here);
    MPI_Comm_free(&local);
    return {ranks, here};
  }
#endif
  return {1, 1};
}

// isph check's estimate is for `check_ranks` MPI ranks (--ranks), each on a machine like this one.
template <int D>
int check_or_run(const isph::Model<D>& c, bool check_only, int check_ranks, const std::string& case_path,
                 const std::string& out_dir, const std::vector<std::string>& overrides, isph::RunOptions& options) {
  // Both refuse a case too large for this machine: check is where a typo in the box should show.
  const auto [ranks, ranks_here] = check_only ? std::pair{check_ranks, 1} : ranks_of_run();
  const isph::RunSize size = isph::estimate_run_size(c, ranks);
  std::optional<double> available = isph::available_memory();
  if (available) *available /= ranks_here;  // the ranks on this machine share its memory
  isph::check_run_size(c, size, available);
  if (check_only) {
    fmt::print("{}: valid ({}{} bod{}, d/dx = {:g}, end_time = {:g}); {}{}\n", case_path, D == 3 ? "3D, " : "",
               c.bodies.size(), c.bodies.size() == 1 ? "y" : "ies", c.numerics.resolution, c.numerics.end_time,
               isph::describe(size), available ? fmt::format(" ({} available)", isph::gib(*available)) : std::string());
    return 0;
  }
  options.directory = out_dir.empty() ? std::filesystem::path("results") / c.name : std::filesystem::path(out_dir);
  isph::prepare_output_directory(options.directory);
  std::ifstream text(case_path, std::ios::binary);
  options.case_text.assign(std::istreambuf_iterator<char>(text), {});
  options.overrides = overrides;
  const auto s = isph::run_case(c, options);
  if (first_rank()) print_summary(s, c, options.directory);
  return s.signal ? 128 + s.signal : 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Past a file-size limit (ulimit -f) a write fails with EFBIG and the run says so, instead of the signal
  // ending it without a word.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"isph: incompressible SPH for rigid bodies settling in a viscous fluid"};
  app.require_subcommand(1);
  app.footer("Case-file keys (see docs/case-file.md):\n" + isph::describe_keys());

  std::string case_path, out_dir;
  std::vector<std::string> overrides;
  int threads = 0;
  auto* run = app.add_subcommand("run", "run a case to its end time");
  run->add_option("case", case_path, "case file (TOML)")->required();
  run->add_option("--out", out_dir, "output directory (default results/<case name>)");
  run->add_option("--set", overrides, "override a case key, e.g. --set numerics.resolution=10")->take_all();
  run->add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 1024));

  auto* check = app.add_subcommand("check", "read and validate a case file, then exit");
  check->add_option("case", case_path, "case file (TOML)")->required();
  check->add_option("--set", overrides, "override a case key")->take_all();
  int check_ranks = 1;
  check->add_option("--ranks", check_ranks, "the memory a rank needs on this many MPI ranks (mpirun -np)")
      ->check(CLI::Range(1, 1 << 20));

  std::string run_dir, checkpoint;
  auto* resume = app.add_subcommand("resume", "continue a stopped run from its latest valid checkpoint");
  resume->add_option("dir", run_dir, "the run's output directory")->required();
  resume->add_option("--set", overrides, "a key to set anew (numerics.end_time, numerics.max_steps, output.*)")
      ->take_all();
  resume->add_option("--threads", threads, "OpenMP threads (default: all cores)")->check(CLI::Range(1, 1024));
  resume->add_option("--checkpoint", checkpoint, "this checkpoint file rather than the latest");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : exit_input;
  }

  try {
    isph::listen_for_stop_signals();
    if (threads > 0) omp_set_num_threads(threads);
    isph::RunOptions options;
    options.progress = isatty(STDERR_FILENO) != 0;
    if (resume->parsed()) {
      const std::optional<std::filesystem::path> chosen =
          checkpoint.empty() ? std::nullopt : std::optional<std::filesystem::path>(checkpoint);
      isph::AnyResumePoint any = isph::find_resume_point(run_dir, overrides, chosen, checkpoint_share());
      return std::visit(
          [&](auto& point) {
            if (first_rank()) {
              for (const auto& r : point.refused)
                std::fprintf(stderr, "isph: %s; taking an earlier one\n", r.c_str());
              std::fprintf(stderr, "isph: resuming from %s (step %lld, t = %.6g)\n", point.file.c_str(),
                           static_cast<long long>(point.checkpoint.state.step), point.checkpoint.state.time);
            }
            options.directory = run_dir;
            isph::prepare_output_directory(options.directory);
            const auto s = isph::resume_case(point.model, options, std::move(point.checkpoint));
            if (first_rank()) print_summary(s, point.model, options.directory);
            return s.signal ? 128 + s.signal : 0;
          },
          any);
    }
    const isph::AnyModel model = isph::read_any_case_file(case_path, overrides);
    return std::visit(
        [&](const auto& c) {
          return check_or_run(c, check->parsed(), check_ranks, case_path, out_dir, overrides, options);
        },
        model);
  } catch (const isph::InputError& e) {
    std::fprintf(stderr, "isph: error: %s\n", e.what());
    return exit_input;
  } catch (const isph::NumericalFailure& e) {
    std::fprintf(stderr, "isph: run failed: %s\n", e.what());
    return exit_numerical;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isph: error: %s\n", e.what());
    return end_every_rank(exit_input);
  }
}
