#pragma once
// The rigid bodies of a run as the step sees them: the rigid projection of Eq. (9)-(11) after every velocity
// update (held bodies take their motion at t), their loads, the contact impulse of the step, and Eq. (17) for
// their motion. Simulation<D> calls these at fixed points of its step; what a body is lives in bodies/,
// contact/ and shapes/. Written once for D = 2 and 3, the contact too (body_contact.hpp).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "isph/bodies/body_motion.hpp"
#include "isph/bodies/rigid_body.hpp"
#include "isph/core/over_ranks.hpp"
#include "isph/core/reproducible_sum.hpp"
#include "isph/model/model.hpp"
#include "isph/operators/operators.hpp"
#include "isph/output/records.hpp"
#include "isph/stepping/body_contact.hpp"
#include "isph/stepping/state.hpp"

namespace isph {

template <int D>
class BodySystem {
 public:
  // The model outlives the system (both belong to one Simulation).
  explicit BodySystem(const Model<D>& model);

  // Takes the bodies of `state` onto its particles: members, the reference shape (a new run: not `resumed`),
  // held motions, shapes and contact partners. InputError where a body holds no particle (on any rank).
  void set_up(State<D>& state, bool resumed);
  // A distributed run's rank, once it keeps its share of the particles (before set_up): from then on a
  // body's members are its particles this rank owns, and every sum over them is taken over the ranks by
  // reproducible sums (core/reproducible_sum.hpp), so that each rank holds the same body states bit for bit,
  // whatever the partition (docs/decisions.md, "Particles over MPI ranks").
  void share(State<D>& state, const OverRanks* ranks) {
    ranks_ = ranks;
    collect_members(state);
  }
  // Held bodies start with their motion at t = 0, free ones with their initial velocities where given.
  void set_initial_motion(State<D>& state);
  // After the particles were reordered.
  void collect_members(State<D>& state) const { isph::collect_members(state.particles, state.bodies); }
  // The bodies' state at the start of the step, from which the step's motion starts.
  void start_step(const State<D>& state);

  // Eq. (9)-(11) for free bodies; held bodies take their motion at time t. keep_state: the bodies' velocities
  // become the projected ones.
  void project(State<D>& state, std::vector<Vec<D>>& u, bool keep_state, double t);
  bool any_held() const { return any_held_; }
  bool any_no_slip() const { return any_no_slip_; }
  // The velocities the viscous term reads: u, with every particle of a no-slip body given the fluid's
  // velocity extrapolated through its outline (boundaries/body_surface.hpp, Eq. S1), from the bodies' motion
  // at the start of the step. One process: a distributed run refuses no-slip bodies (Simulation).
  void surface_velocities(const State<D>& state, const Neighbourhood<D>& nb, std::vector<Vec<D>>& u) const;
  // A held body is a Dirichlet boundary of the implicit viscous solve: its rows read u* = its rigid velocity
  // at t (the right-hand side `rhs` and the guess `u` set there, the scale 0).
  void hold_rows(const State<D>& state, double t, std::vector<Vec<D>>& rhs, std::vector<double>& scale,
                 std::vector<Vec<D>>& u) const;
  // The viscous load on each body: sum m_j a_j over its particles, a_j = div(tau)_j / (rho_j Re); set as the
  // step's first load, or added to the loads since clear_loads().
  template <class Acceleration>
  void set_viscous_loads(const State<D>& state, Acceleration&& a) { viscous_loads(state, a, false); }
  template <class Acceleration>
  void add_viscous_loads(const State<D>& state, Acceleration&& a) { viscous_loads(state, a, true); }
  void clear_loads() { std::fill(loads_.begin(), loads_.end(), FluidLoad<D>{}); }
  // And the pressure's, the momentum rate of the correction from u* to u.
  void add_pressure_loads(const State<D>& state, const std::vector<Vec<D>>& u, const std::vector<Vec<D>>& u_star,
                          double dt);
  // The contact impulse of the step (body_contact.hpp), given to the free bodies' particles in u* as a rigid
  // velocity increment.
  void apply_contact(const State<D>& state, double dt, std::vector<Vec<D>>& u_star);
  // Eq. (17) for the bodies: centre and orientation by the trapezoidal rule, plus the contact's
  // displacement, and their particles placed rigidly.
  void move(State<D>& state, double dt);
  // The closest outlines where the bodies stand now, as the contact sees them: the overlap check.
  ClosestApproach closest_approach(const State<D>& state) { return contact_.closest(state.bodies); }

  const std::vector<FluidLoad<D>>& loads() const { return loads_; }
  const ContactReport& contact_report() const { return contact_.report(); }
  // The body force on body b's particles, sum m_j f_j (Eq. 4).
  FluidLoad<D> body_force_load(const State<D>& state, std::size_t b) const;
  // Mean over the solid particles of body b of the body force along gravity, (1 - 1/rho) |g| (notes §6).
  double driving_force(const State<D>& state, std::size_t b) const;

 private:
  template <class Acceleration>
  void viscous_loads(const State<D>& state, Acceleration&& a, bool add);
  // Each body's load over its particles, visit(b, add) giving body b's terms (sum_over_members); `add` to
  // loads_, or set.
  template <class Visit>
  void gather_loads(std::size_t bodies, Visit&& visit, bool add);
  // sums[b] = the sum of the terms visit(b, add) gives add: as they come on one process (bit for bit the
  // sums of before), over the ranks by reproducible sums.
  template <class Sums, class Visit>
  void sum_over_members(std::vector<Sums>& sums, Visit&& visit) const;

  const Model<D>& model_;
  const OverRanks* ranks_ = nullptr;  // the other ranks of a distributed run, or none
  std::vector<HeldMotion<D>> held_;   // one per body; used by fixed and prescribed ones
  bool any_held_ = false;             // a fixed or prescribed body: a Dirichlet row of the implicit solve
  bool any_no_slip_ = false;          // a body whose surface is "no_slip"
  std::vector<BodyShape<D>> shapes_;  // one per body, in its own frame
  BodyContact<D> contact_;
  std::vector<FluidLoad<D>> loads_;
  std::vector<BodyState<D>> before_;
  std::vector<RigidMotion<D>> motions_;
  // The sums of the step's stages, one per body (the whole body's once taken over the ranks).
  std::vector<MomentumSums<D>> momentum_;
  std::vector<SpinSums<D>> spin_;
  std::vector<FluidLoad<D>> partial_loads_;
};

template <int D>
template <class Sums, class Visit>
void BodySystem<D>::sum_over_members(std::vector<Sums>& sums, Visit&& visit) const {
  if (ranks_) {
    reproducible_sums(*ranks_, sums, visit);
    return;
  }
  for_each_body(sums.size(), [&](std::size_t b) {
    Sums sum{};
    visit(b, [&](const Sums& term) { sum += term; });
    sums[b] = sum;
  });
}

template <int D>
template <class Visit>
void BodySystem<D>::gather_loads(std::size_t bodies, Visit&& visit, bool add) {
  partial_loads_.resize(bodies);
  sum_over_members(partial_loads_, visit);
  for (std::size_t b = 0; b < bodies; ++b)
    loads_[b] = add ? loads_[b] + partial_loads_[b] : partial_loads_[b];
}

template <int D>
template <class Acceleration>
void BodySystem<D>::viscous_loads(const State<D>& state, Acceleration&& a, bool add) {
  gather_loads(
      state.bodies.size(),
      [&](std::size_t b, auto&& add_term) {
        load_terms(state.bodies[b], state.particles, model_.domain, a, add_term);
      },
      add);
}

}  // namespace isph
