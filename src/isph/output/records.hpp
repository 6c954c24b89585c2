#pragma once
// What one step reports and what a run sums up; the writers in this folder turn them into files.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "isph/bodies/body_state.hpp"
#include "isph/model/fluid.hpp"

namespace isph {

template <int D>
struct StepRecord {
  std::int64_t step = 0;
  double t = 0.0;  // time at the end of the step
  double dt = 0.0;
  std::string dt_limit;  // "cfl", "force", "dt_max", "viscous"
  double u_max = 0.0;
  int ppe_iterations = 0;
  double ppe_residual = 0.0;
  double divergence_max = 0.0;        // max |div u*| before projection
  double psi_min = 0.0;               // min number density over real particles
  double kinetic_energy = 0.0;        // sum_i rho_i |u_i|^2 / (2 psi_i) at the end of the step
  std::int64_t wall_reflections = 0;  // particles put back inside the box this step
  int viscous_iterations = 0;         // of the implicit viscous solve; 0 when explicit
  int contacts = 0;                   // body pairs and body-wall contacts the contact law acted on
  int contact_substeps = 0;           // sub-steps of the body dynamics under contact; 0: none within reach
  double gap_min = 0.0;               // closest outlines, or the contact's reach when nothing is closer
  std::vector<BodyState<D>> bodies;
  std::vector<FluidLoad<D>> loads;  // one per body, beside bodies
};

struct PhaseTimes {  // wall seconds spent in each phase of the step loop
  double neighbours = 0.0, operators = 0.0, assembly = 0.0, solve = 0.0, output = 0.0;
};

// A distributed run's exchanges with the other ranks, wall seconds on one rank: the migration to the parts
// (and the partitions), the halo's builds, and the refreshes of the copies' fields. The first two are part
// of the neighbours' phase, the refreshes of the phase that asked for each.
struct ExchangeTimes {
  double migration = 0.0, halo = 0.0, refresh = 0.0;
};

// One body's fluid load and motion, time-weighted over the summary's window (output/body_means.hpp).
template <int D>
struct BodyMotionMeans {
  Vec<D> force;
  Spin<D> torque{};
  Vec<D> velocity;
  Spin<D> omega{};
};

// What the summary says of one body: its means over the window (none when no step ended in it), where it
// ended and how it moved then, and its size.
template <int D>
struct BodySummary {
  std::optional<BodyMotionMeans<D>> means;
  Vec<D> final_centre;
  Orientation<D> final_orientation{};
  Vec<D> final_velocity;
  Spin<D> final_omega{};
  Vec<D> body_force;  // sum m_j f_j over its particles at the end: the weight less buoyancy the fluid must carry
  // The diameter of the disk of equal area, the sphere of equal volume (equivalent_diameter of the shape).
  double diameter = 0.0;

  // The particle Reynolds number of the mean velocity, Re_p = |U_mean| D / nu with nu = 1 / Re in the case's
  // units (the same number in any units); none without means.
  std::optional<double> particle_reynolds(double reynolds) const {
    if (!means) return std::nullopt;
    return norm(means->velocity) * diameter * reynolds;
  }
};

template <int D>
struct RunSummary {
  std::string case_name;
  static constexpr int dimension = D;  // of the case
  std::string status = "running";  // "completed", "failed", "interrupted", "running"
  std::string failure;             // the message, when failed
  int signal = 0;                  // the signal that interrupted the run (SIGINT, SIGTERM); 0: none
  std::optional<std::int64_t> resumed_from;  // the step of the checkpoint this leg of the run started from
  std::int64_t particles = 0;
  std::int64_t solid_particles = 0;
  int ranks = 1;  // MPI ranks of a distributed run, and the fewest and most particles a rank owned at the end
  std::int64_t rank_particles_min = 0, rank_particles_max = 0;
  double halo_copies_min = 0.0, halo_copies_max = 0.0;  // a rank's halo copies, mean over the steps
  ExchangeTimes exchange;  // rank 0's, in a distributed run
  double resolution = 0.0;
  double reynolds = 0.0;
  std::optional<PhysicalScales> physical;  // the scales of a case written in physical units: x L, u U, t L/U
  std::int64_t steps = 0;
  double end_time = 0.0;          // simulated time reached
  // The paper's observable (model/output.hpp crossing_height): the first body's first crossing of that
  // height, t and u_y there; none without a crossing height or before the crossing.
  std::optional<double> crossing_height;
  std::optional<double> t_at_crossing;
  std::optional<double> uy_at_crossing;
  double max_lateral_drift = 0.0;  // max |x - x0| of the first body before it reaches y = 1
  double wall_seconds = 0.0;
  double particle_steps_per_second = 0.0;
  double ppe_iterations_mean = 0.0;
  double driving_force_mean = 0.0;  // mean of (1 - 1/rho) over the first body's solid particles (notes §6)
  std::vector<BodySummary<D>> bodies;  // one per body, in the case's order
  double means_from = 0.0;          // the start of the bodies' means' window (output/body_means.hpp)
  double kinetic_energy = 0.0;      // of the last step (StepRecord), for a fluid alone
  double u_max = 0.0;
  PhaseTimes times;
};

}  // namespace isph
