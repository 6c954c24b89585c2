#include "isph/run/run.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numeric>
#include <optional>
#include <utility>
#include <vector>

#include "isph/cases/case_file.hpp"
#include "isph/core/reproducible_sum.hpp"
#include "isph/core/errors.hpp"
#include "isph/core/stop_request.hpp"
#include "isph/core/timer.hpp"
#include "isph/output/atomic_file.hpp"
#include "isph/output/bodies_csv.hpp"
#include "isph/output/body_means.hpp"
#include "isph/output/history_csv.hpp"
#include "isph/output/summary_json.hpp"
#include "isph/output/vtk_outlines.hpp"
#include "isph/output/vtk_snapshots.hpp"
#include "isph/stepping/body_outlines.hpp"
#include "isph/restart/run_progress.hpp"
#include "isph/stepping/simulation.hpp"
#ifdef ISPH_HAVE_DISTRIBUTION
#include "isph/distribution/mpi_exchange.hpp"
#endif

namespace isph {

namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t checkpoints_kept = 2;

// The first time of a schedule of this interval after t (with the schedules' 1e-9 against rounding), as a
// product, so that a tiny interval costs no loop.
double next_after(double t, double interval) { return interval * (std::floor((t + 1e-9) / interval) + 1.0); }

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

template <int D>
void print_progress(const StepRecord<D>& r, double end_time, double wall, double t_start) {
  const double eta = r.t > t_start ? wall * (end_time - r.t) / (r.t - t_start) : 0.0;
  std::fprintf(stderr, "\r  t = %7.3f / %g  step %6lld  dt %.4f (%s)  ppe %3d it  y = %7.4f  ETA %5.0f s   ",
               r.t, end_time, static_cast<long long>(r.step), r.dt, r.dt_limit.c_str(), r.ppe_iterations,
               r.bodies.empty() ? 0.0 : r.bodies[0].centre.y, eta);
}

void print_phase_times(const PhaseTimes& t, double wall) {
  std::fprintf(stderr,
               "phase times [s]: neighbours %.2f, operators %.2f, assembly %.2f, solve %.2f, output %.2f, "
               "total %.2f\n",
               t.neighbours, t.operators, t.assembly, t.solve, t.output, wall);
}

PhaseTimes operator+(const PhaseTimes& a, const PhaseTimes& b) {
  return {a.neighbours + b.neighbours, a.operators + b.operators, a.assembly + b.assembly, a.solve + b.solve,
          a.output + b.output};
}

void draw_plots(const std::filesystem::path& dir) {
  const std::string script = ISPH_PLOT_SCRIPT;
  if (!std::filesystem::exists(script) || !std::filesystem::exists("/usr/bin/python3")) {
    std::fprintf(stderr, "isph: plots skipped (no %s or /usr/bin/python3)\n", script.c_str());
    return;
  }
  const std::string command = fmt::format("/usr/bin/python3 '{}' '{}'", script, dir.string());
  if (std::system(command.c_str()) != 0) std::fprintf(stderr, "isph: plotting failed: %s\n", command.c_str());
}

// The case's Simulation: on this process alone, or, where mpirun started several ranks, this rank's share of
// a distributed run (docs/decisions.md, "Particles over MPI ranks").
// A resumed run's from its checkpoint's state: the whole, or this rank's share of it (checkpoint_share).
template <int D>
std::unique_ptr<Simulation<D>> make_simulation(const Model<D>& c, std::optional<State<D>> resumed) {
#ifdef ISPH_HAVE_DISTRIBUTION
  if (started_on_several_ranks()) {
    auto ranks = std::make_unique<MpiExchange<D>>(MPI_COMM_WORLD, c.domain);
    if (resumed) return std::make_unique<Simulation<D>>(c, std::move(*resumed), std::move(ranks));
    return std::make_unique<Simulation<D>>(c, std::move(ranks));
  }
#endif
  if (resumed) return std::make_unique<Simulation<D>>(c, std::move(*resumed));
  return std::make_unique<Simulation<D>>(c);
}

// One leg of a run, from its initial state or from a checkpoint, with the outputs it writes. The bodies'
// figures beside the snapshots are their outlines in 2D and their surfaces in 3D; the paper's observables
// (the crossing, the drift) are 2D alone so far.
template <int D>
class RunLoop {
 public:
  RunLoop(const Model<D>& c, const RunOptions& options, std::optional<Checkpoint<D>> from)
      : c_(c), options_(options), start_(Clock::now()), last_checkpoint_(start_) {
    std::filesystem::create_directories(options_.directory);
    const bool resumed = from.has_value();
    if (resumed) {
      progress_ = from->progress;
      overrides_ = from->case_of.overrides;
      summary_.resumed_from = from->state.step;
      sim_ = make_simulation(c_, std::optional<State<D>>(std::move(from->state)));
      if (!sim_->ranks()) sim_->restore_solver(from->solver);  // a share has none (read_checkpoint)
    } else {
      overrides_ = options_.overrides;
      sim_ = make_simulation<D>(c_, std::nullopt);
    }
    // A distributed run's files that are one for the run are rank 0's; each rank writes its snapshots.
    if (const RankExchange<D>* ranks = sim_->ranks()) {
      lead_ = ranks->rank() == 0;
      summary_.ranks = ranks->ranks();
    }
    if (!resumed && lead_) {
      std::filesystem::remove(options_.directory / "summary.json");  // an earlier run's, if any
      if (!options_.case_text.empty()) write_file_atomically(options_.directory / "case.toml", options_.case_text);
    }
    t_start_ = sim_->time();
    summary_.case_name = c_.name;
    summary_.particles = static_cast<std::int64_t>(
        sum_over_ranks(sim_->ranks(), static_cast<double>(sim_->particles().size())));
    double solid = 0.0;  // a body's members on a rank are the particles it owns
    for (const auto& b : sim_->bodies()) solid += static_cast<double>(b.members.size());
    summary_.solid_particles = static_cast<std::int64_t>(sum_over_ranks(sim_->ranks(), solid));
    summary_.resolution = c_.numerics.resolution;
    summary_.reynolds = c_.fluid.reynolds;
    summary_.physical = c_.physical;

    const auto at = [&](double bytes) {
      return resumed ? std::optional<std::uintmax_t>(static_cast<std::uintmax_t>(bytes)) : std::nullopt;
    };
    if (lead_)
      history_.emplace(options_.directory / "history.csv", c_.bodies.size(),
                       static_cast<std::size_t>(c_.output.history_bodies), at(progress_.history_bytes));
    if (lead_ && !c_.bodies.empty())
      bodies_csv_.emplace(options_.directory / "bodies.csv", at(progress_.bodies_bytes));
    if (c_.output.snapshot_interval > 0.0 || c_.output.crossing_height) {
      if (const RankExchange<D>* ranks = sim_->ranks())
        snapshots_.emplace(options_.directory, ranks->rank(), ranks->ranks());
      else
        snapshots_.emplace(options_.directory);
      if (lead_ && !c_.bodies.empty()) {  // the outlines follow the bodies' states, which every rank holds
        figures_.emplace(*sim_);
        figure_series_.emplace(options_.directory);
      }
      if (resumed) {
        snapshots_->resume(progress_.snapshot_times);
        if (figure_series_) figure_series_->resume(progress_.outline_times);
      }
    }
    // The means of the summary: over the last tenth of the planned run (output/body_means.hpp), its start
    // less the snapshots' 1e-9 so that rounding in t does not move the step that ends there out of the
    // window. A resumed run with another end time opens its window afresh, at the checkpoint at the earliest.
    const double window_start = 0.9 * c_.numerics.end_time - 1e-9;
    if (resumed) {
      body_means_.emplace(BodyMeans<D>::restored(progress_.body_means));
      if (body_means_->window_start() != window_start) {
        std::vector<BodyState<D>> now;
        for (const auto& b : sim_->bodies()) now.push_back(b.state);
        body_means_.emplace(std::max(window_start, sim_->time()), std::move(now));
      }
    } else {
      std::vector<BodyState<D>> initial;
      for (const auto& b : sim_->bodies()) initial.push_back(b.state);
      body_means_.emplace(window_start, std::move(initial));
      if constexpr (D == 2) if (!sim_->bodies().empty()) {  // the paper's observables (observe_first_body)
        progress_.start_centre = sim_->bodies()[0].state.centre;
        if (c_.output.crossing_height) {
          progress_.crossing.height = *c_.output.crossing_height;
          progress_.crossing.observe(0.0, progress_.start_centre.y, 0.0);
        }
      }
      progress_.next_checkpoint = checkpoint_interval();
    }
  }

  RunSummary<D> run() {
    try {
      // The series by time starts at t = 0; the crossing's snapshot alone (snapshot_interval 0) is just that.
      if (periodic_snapshots() && !summary_.resumed_from) write_snapshot();
      if (!summary_.resumed_from) progress_.next_snapshot += c_.output.snapshot_interval;
      while (sim_->time() < c_.numerics.end_time - 1e-12 &&
             (c_.numerics.max_steps == 0 || sim_->steps() < c_.numerics.max_steps)) {
        step();
        // Every rank of a distributed run stops at the same step: at the first rank's signal.
        if (const int signal = static_cast<int>(max_over_ranks(sim_->ranks(), stop_signal()))) {
          summary_.signal = signal;
          if (checkpoints()) checkpoint();
          finish("interrupted");
          return summary_;
        }
        if (checkpoint_due()) checkpoint();
      }
    } catch (const NumericalFailure& e) {
      summary_.failure = e.what();
      if (periodic_snapshots()) write_snapshot();
      finish("failed");
      throw;
    } catch (const std::runtime_error& e) {  // an output that cannot be written (a full disk): keep the rest
      summary_.failure = e.what();
      try {
        finish("failed", false);
      } catch (const std::exception&) {  // the summary cannot be written either: the files keep what stands
      }
      throw;
    }
    if (checkpoints() && last_checkpoint_step_ != sim_->steps()) checkpoint();
    finish("completed");
    return summary_;
  }

 private:
  double checkpoint_interval() const {
    return c_.output.checkpoint_interval > 0.0 ? c_.output.checkpoint_interval : 0.25 * c_.numerics.end_time;
  }

  bool periodic_snapshots() const { return snapshots_ && c_.output.snapshot_interval > 0.0; }

  bool checkpoints() const { return c_.output.checkpoints; }

  bool checkpoint_due() const {
    if (!checkpoints()) return false;
    const double wall = c_.output.checkpoint_wall_interval;
    const bool due = sim_->time() >= progress_.next_checkpoint - 1e-9 ||
                     (wall > 0.0 && seconds_since(last_checkpoint_) >= wall);
    return max_over_ranks(sim_->ranks(), due ? 1.0 : 0.0) > 0.0;  // every rank's clock: at the first's
  }

  void step() {
    const StepRecord<D> r = sim_->advance();
    {
      ScopedTimer timer(output_time_.output);
      if (history_) history_->write(r);
      if (bodies_csv_ && r.t >= progress_.next_bodies_row - 1e-9) {
        bodies_csv_->write(r);
        if (c_.output.bodies_interval > 0.0) progress_.next_bodies_row = next_after(r.t, c_.output.bodies_interval);
      }
    }
    body_means_->add(r);
    progress_.ppe_iterations += r.ppe_iterations;
    progress_.kinetic_energy = r.kinetic_energy;
    progress_.u_max = r.u_max;
    if constexpr (D == 2) observe_first_body(r);
    if (periodic_snapshots() && sim_->time() >= progress_.next_snapshot - 1e-9) {
      write_snapshot();
      progress_.next_snapshot = next_after(sim_->time(), c_.output.snapshot_interval);
    }
    if (lead_ && options_.progress && seconds_since(last_progress_) > c_.output.progress_interval) {
      print_progress(r, c_.numerics.end_time, seconds_since(start_), t_start_);
      last_progress_ = Clock::now();
    }
  }

  // The paper's observables of the first body: its crossing of output.crossing_height (and the snapshot
  // there), its lateral drift before y = 1 and the driving force.
  void observe_first_body(const StepRecord<D>& r) {
    if (!r.bodies.empty()) {
      const BodyState<D>& b = r.bodies[0];
      if (c_.output.crossing_height) progress_.crossing.observe(r.t, b.centre.y, b.velocity.y);
      if (b.centre.y <= 1.0) progress_.lateral_open = false;
      if (progress_.lateral_open)
        progress_.max_lateral_drift = std::max(progress_.max_lateral_drift,
                                               std::abs(c_.domain.separation(b.centre, progress_.start_centre).x));
      progress_.driving += sim_->driving_force(0);
      if (snapshots_ && c_.output.crossing_height && !progress_.height_snapshot_done &&
          b.centre.y <= *c_.output.crossing_height) {
        write_snapshot();
        progress_.height_snapshot_done = true;
      }
    }
  }

  void write_snapshot() {
    if (sim_->time() == progress_.last_snapshot) return;  // a failure right after a snapshot adds none
    progress_.last_snapshot = sim_->time();
    ScopedTimer timer(output_time_.output);
    // Snapshots show the pressure with its mean removed; the run keeps its own (the solver's warm start),
    // so that writing output never changes the solution.
    auto& p = sim_->particles().pressure;
    kept_pressure_.assign(p.begin(), p.end());
    const double total = sim_->ranks()  // over the ranks the same whatever the partition
                             ? sum_over_particles(sim_->ranks(), p.size(), [&](std::size_t i) { return p[i]; })
                             : std::accumulate(p.begin(), p.end(), 0.0);
    const double mean = total / sum_over_ranks(sim_->ranks(), static_cast<double>(p.size()));
    for (double& v : p) v -= mean;
    snapshots_->write(sim_->particles(), sim_->time());
    p.swap(kept_pressure_);
    if (figure_series_) figure_series_->write(figures_->placed(*sim_), sim_->time());
  }

  // The state after this step, with the loop's own (restart/checkpoint_file.hpp); the older ones beyond
  // the last two are removed once it stands.
  void checkpoint() {
    ScopedTimer timer(output_time_.output);
    const auto folder = checkpoint_folder(options_.directory);
    std::filesystem::create_directories(folder);
    RunProgress now = progress_;
    now.body_means = body_means_->saved();
    now.history_bytes = history_ ? static_cast<double>(history_->size()) : 0.0;  // rank 0's is written
    now.bodies_bytes = bodies_csv_ ? static_cast<double>(bodies_csv_->size()) : 0.0;
    if (snapshots_) now.snapshot_times = snapshots_->times();
    if (figure_series_) now.outline_times = figure_series_->times();
    now.wall_seconds = progress_.wall_seconds + seconds_since(start_);
    now.times = progress_.times + sim_->times() + output_time_;
    const RankExchange<D>* ranks = sim_->ranks();
    write_checkpoint(folder / checkpoint_name(sim_->steps()), {c_.name, model_listing(c_), overrides_},
                     sim_->state(), sim_->solver_memory(), now,
                     ranks ? CheckpointShare{ranks->rank(), ranks->ranks()} : CheckpointShare{});
    last_checkpoint_ = Clock::now();
    last_checkpoint_step_ = sim_->steps();
    progress_.next_checkpoint = next_after(sim_->time(), checkpoint_interval());

    if (!lead_) return;
    std::vector<std::filesystem::path> kept;
    for (const auto& entry : std::filesystem::directory_iterator(folder))
      if (entry.path().extension() == ".h5") kept.push_back(entry.path());
    std::sort(kept.rbegin(), kept.rend());  // newest first: the names sort by step
    for (std::size_t k = checkpoints_kept; k < kept.size(); ++k) std::filesystem::remove(kept[k]);
  }

  // `together`: every rank of a distributed run ends here alike (not after one rank's own error).
  void finish(const std::string& status, bool together = true) {
    summary_.status = status;
    summary_.steps = sim_->steps();
    summary_.end_time = sim_->time();
    summary_.crossing_height = c_.output.crossing_height;
    summary_.t_at_crossing = progress_.crossing.t;
    summary_.uy_at_crossing = progress_.crossing.v;
    summary_.kinetic_energy = progress_.kinetic_energy;
    summary_.u_max = progress_.u_max;
    summary_.max_lateral_drift = progress_.max_lateral_drift;
    summary_.wall_seconds = progress_.wall_seconds + seconds_since(start_);
    summary_.particle_steps_per_second =
        summary_.wall_seconds > 0.0
            ? static_cast<double>(summary_.particles * summary_.steps) / summary_.wall_seconds
            : 0.0;
    const double steps = static_cast<double>(summary_.steps);
    summary_.ppe_iterations_mean = summary_.steps > 0 ? progress_.ppe_iterations / steps : 0.0;
    summary_.driving_force_mean = summary_.steps > 0 ? progress_.driving / steps : 0.0;
    summary_.bodies = body_means_->summary();
    summary_.means_from = body_means_->window_start();
    for (std::size_t b = 0; b < summary_.bodies.size(); ++b) {
      if (together || !sim_->ranks())  // over the ranks, a sum that all must take
        summary_.bodies[b].body_force = sim_->body_force_load(b).force;
      summary_.bodies[b].diameter = shape_of(c_.bodies[b], b).equivalent_diameter();
    }
    summary_.times = progress_.times + sim_->times();
    summary_.times.output += output_time_.output;
    summary_.rank_particles_min = summary_.rank_particles_max =
        static_cast<std::int64_t>(sim_->particles().size());
    if (const RankExchange<D>* ranks = together ? sim_->ranks() : nullptr) {
      summary_.exchange = ranks->times();
      const auto [least, most] = ranks->owned_range();
      summary_.rank_particles_min = static_cast<std::int64_t>(least);
      summary_.rank_particles_max = static_cast<std::int64_t>(most);
      std::tie(summary_.halo_copies_min, summary_.halo_copies_max) = ranks->halo_copies_range();
    }
    if (!lead_) return;
    write_summary_json(options_.directory / "summary.json", summary_);
    if (options_.progress) std::fputc('\n', stderr);
    print_phase_times(summary_.times, summary_.wall_seconds);
    if (summary_.ranks > 1)
      std::fprintf(stderr,
                   "exchange times on rank 0 [s]: migration %.2f, halo %.2f (both in neighbours), refresh %.2f\n",
                   summary_.exchange.migration, summary_.exchange.halo, summary_.exchange.refresh);
    if (c_.output.plots) draw_plots(options_.directory);
  }

  const Model<D>& c_;
  const RunOptions& options_;
  Clock::time_point start_, last_checkpoint_, last_progress_ = Clock::now();
  std::unique_ptr<Simulation<D>> sim_;
  bool lead_ = true;  // writes the run's own files: this process alone, or rank 0 of a distributed run
  std::vector<std::string> overrides_;
  RunSummary<D> summary_;
  RunProgress progress_;
  double t_start_ = 0.0;
  std::int64_t last_checkpoint_step_ = -1;
  std::optional<HistoryCsv<D>> history_;
  std::optional<BodiesCsv<D>> bodies_csv_;
  std::optional<BodyMeans<D>> body_means_;
  std::optional<VtkSeries> snapshots_;
  std::optional<BodyFigures<D>> figures_;          // each body's outline (2D) or surface (3D), made once
  std::optional<VtkBodySeries<D>> figure_series_;  // outlines.pvd in 2D, surfaces.pvd in 3D
  PhaseTimes output_time_;
  std::vector<double> kept_pressure_;
};

}  // namespace

template <int D>
RunSummary<D> run_case(const Model<D>& c, const RunOptions& options) {
  return RunLoop<D>(c, options, std::nullopt).run();
}

template <int D>
RunSummary<D> resume_case(const Model<D>& c, const RunOptions& options, Checkpoint<D> from) {
  return RunLoop<D>(c, options, std::move(from)).run();
}

template RunSummary<2> run_case(const Model<2>&, const RunOptions&);
template RunSummary<3> run_case(const Model<3>&, const RunOptions&);
template RunSummary<2> resume_case(const Model<2>&, const RunOptions&, Checkpoint<2>);
template RunSummary<3> resume_case(const Model<3>&, const RunOptions&, Checkpoint<3>);

}  // namespace isph
