// Invariants of whole steps of isph::Simulation on the paper's case C100 (cases/paper/C100.toml) at a coarse
// resolution, d/dx = 8 (12,300 particles), the pressure solve on this process:
//  - the projection (Eq. 15-16) removes most of the divergence of the predicted velocity u*;
//  - two simulations in one process are independent and deterministic: stepped alternately they stay
//    bit-identical;
//  - reordering the particles by cell changes only the order of floating-point sums: runs that reorder every
//    step or only once agree by particle id to round-off when the pressure solve is tight, and to what its
//    tolerance leaves otherwise.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "../unit/support.hpp"
#include "isph/cases/case_file.hpp"
#include "isph/core/errors.hpp"
#include "isph/stepping/simulation.hpp"

namespace isph {
namespace {

std::string c100_text() {
  std::ifstream in(std::string(ISPH_SOURCE_DIR) + "/cases/paper/C100.toml");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// C100 at d/dx = 8, one process, no output; `solver` and any further overrides.
Model<2> c100(const std::string& solver, std::vector<std::string> more = {}) {
  std::vector<std::string> sets = {"numerics.resolution=8",
                                   "numerics.ppe_solver=" + solver, "output.snapshot_interval=0",
                                   "output.plots=false"};
  sets.insert(sets.end(), more.begin(), more.end());
  return read_case_string(c100_text(), sets, "C100");
}

std::unique_ptr<Simulation<2>> make_simulation(const Model<2>& c) {
  try {
    return std::make_unique<Simulation<2>>(c);
  } catch (const InputError&) {  // bicgstab-amg in a build without hypre
    return nullptr;
  }
}

// A field indexed by the particles' stable id (the simulation reorders them by cell).
std::vector<Vec2> by_id(const ParticleSet<2>& p, const std::vector<Vec2>& field) {
  std::vector<Vec2> out(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) out[static_cast<std::size_t>(p.id[i])] = field[i];
  return out;
}

double max_difference(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  double m = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double d = norm(a[k] - b[k]);
    m = d <= m ? m : d;  // keeps a NaN
  }
  return m;
}

bool bit_identical(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec2)) == 0;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// ---- a. The projection removes the divergence of u*.
//
// record.divergence_max is max_i |div u*_i| (the corrected divergence, before the pressure correction), and
// pressure_source() is -div u*_i / dt less its volume-weighted mean (0 at the pinned row). The velocity after
// the correction, u^{n+1}, is private to the step until move() swaps it into particles().velocity, and move()
// also advances the positions. So the test drives one step through the public phases of advance()
// (find_neighbours, update_phases, step_bounds, predict, assemble_pressure, solve_pressure, correct, move)
// with the positions r^n saved before move(), and evaluates div u^{n+1} with isph::divergence on a
// test::Cloud built from r^n: the same mirror images, neighbours, psi and corrective tensor (det_min of the
// case) as the step's operators (the step's own neighbour list and correction are private; the Cloud
// reproduces them, neighbour order aside: its psi is checked against the step's to rounding). That step's
// shifting and body bookkeeping are not those of advance() (shift_ and bodies_before_ are private), so the
// simulation is not stepped further.
//
// The projection is approximate: the PPE's operator (Eq. 20) is not the divergence of the corrected gradient
// (on rings it has the zeroth-moment term g . m_i of test_operators), so div u^{n+1} does not vanish.
// Measured at step 6 of C100, d/dx = 8 (dt = 0.1): max |div u*| 0.071; max |div u^{n+1}| 0.0178 (ratio 0.25);
// next to the body (solid, and fluid within 3h of the outline), where div u* lives, rms 0.027 -> 0.0068
// (0.25); elsewhere div u* is small and the correction does not reduce it (near walls max 1.25e-3 -> 1.37e-3,
// bulk 5.4e-4 -> 3.4e-4), but keeps it below 2% of max |div u*|. (At step 1, from rest, div u* is exactly 0
// away from the body, and the correction leaves 5e-4 there.)
TEST(SimulationInvariants, ProjectionRemovesMostOfTheDivergenceOfTheIntermediateVelocity) {
  const auto start = std::chrono::steady_clock::now();
  const Model<2> c = c100("bicgstab-ilut");
  Simulation<2> sim(c);
  for (int k = 0; k < 5; ++k) sim.advance();

  sim.find_neighbours();
  sim.update_phases();
  const StepBounds bounds = sim.step_bounds();
  const TimeStep dt = choose_time_step(c.numerics, c.h(), c.fluid.reynolds, bounds);
  sim.predict(dt.dt);
  double divergence_star = 0.0;
  sim.assemble_pressure(dt.dt, divergence_star);
  const Vector source = sim.pressure_source();  // -div u* / dt, less its mean
  const SolveReport solve = sim.solve_pressure();
  ASSERT_TRUE(solve.converged);
  sim.correct(dt.dt);
  const std::vector<Vec2> positions = sim.particles().position;  // r^n
  const std::vector<double> psi = sim.particles().number_density;
  sim.move(dt.dt);
  const std::vector<Vec2>& u_new = sim.particles().velocity;  // u^{n+1}

  const test::Cloud cloud(positions, c.domain.width, c.domain.height, c.h(), c.numerics.kernel,
                          c.numerics.tensor_det_min);
  double psi_error = 0.0;
  for (std::size_t i = 0; i < psi.size(); ++i)
    psi_error = std::max(psi_error, std::abs(cloud.psi[i] / psi[i] - 1.0));
  ASSERT_LT(psi_error, 1e-13) << "the Cloud must reproduce the step's configuration";

  const ParticleSet<2>& p = sim.particles();
  const Vec2 centre = c.bodies[0].center;
  const double near = 0.5 * c.bodies[0].diameter + cloud.support();
  const double moved = norm(sim.bodies()[0].state.centre - centre);
  double max_new = 0.0, max_new_away = 0.0, max_star_away = 0.0;
  double sum_star_near = 0.0, sum_new_near = 0.0;
  std::size_t count_near = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const double d_new = std::abs(divergence(cloud.nb(), cloud.correction, u_new, i));
    const double d_star = std::abs(source[static_cast<Eigen::Index>(i)]) * dt.dt;
    max_new = d_new <= max_new ? max_new : d_new;  // keeps a NaN
    if (p.is_solid(i) || norm(positions[i] - centre) < near + moved) {
      sum_star_near += d_star * d_star;
      sum_new_near += d_new * d_new;
      ++count_near;
    } else {
      max_new_away = d_new <= max_new_away ? max_new_away : d_new;
      max_star_away = std::max(max_star_away, d_star);
    }
  }
  const double rms_star_near = std::sqrt(sum_star_near / static_cast<double>(count_near));
  const double rms_new_near = std::sqrt(sum_new_near / static_cast<double>(count_near));
  std::cout << "C100 d/dx = 8, step 6 (dt " << dt.dt << ", " << dt.limit << "): max |div u*| "
            << divergence_star << ", max |div u^{n+1}| " << max_new << " (ratio " << max_new / divergence_star
            << "); next to the body (" << count_near << " particles) rms " << rms_star_near << " -> "
            << rms_new_near << " (ratio " << rms_new_near / rms_star_near << "); elsewhere max "
            << max_star_away << " -> " << max_new_away << "; PPE " << solve.iterations << " iterations; "
            << seconds_since(start) << " s\n";
  ASSERT_GT(divergence_star, 0.0);
  ASSERT_GT(count_near, 100u);
  EXPECT_LT(max_new, 0.4 * divergence_star);
  EXPECT_LT(rms_new_near, 0.4 * rms_star_near);
  EXPECT_LT(max_new_away, 0.05 * divergence_star);
}

// ---- b. Two simulations in one process, stepped alternately, stay bit-identical.
//
// No global state (simulation.hpp): the solver objects, scratch and workspaces belong to each simulation.
// Bitwise equality also needs every reduction to be reproducible: sum_over is an OpenMP reduction, whose
// combination order is fixed for up to two threads only (0 + p0 + p1 = 0 + p1 + p0); the test runs on at most
// two threads so that it checks the independence of the two simulations, not OpenMP's combination order.
class TwoSimulations : public ::testing::TestWithParam<const char*> {};

// Limits OpenMP to at most two threads for the scope, and restores the count on the way out (ASSERTs too).
struct AtMostTwoThreads {
  AtMostTwoThreads() : saved(omp_get_max_threads()) { omp_set_num_threads(std::min(saved, 2)); }
  ~AtMostTwoThreads() { omp_set_num_threads(saved); }
  int threads() const { return std::min(saved, 2); }
  int saved;
};

TEST_P(TwoSimulations, SteppedAlternatelyStayBitIdentical) {
  const AtMostTwoThreads limit;
  const auto start = std::chrono::steady_clock::now();
  const Model<2> c = c100(GetParam());
  auto a = make_simulation(c);
  if (!a) GTEST_SKIP() << GetParam() << " is not available in this build";
  Simulation<2> b(c);
  constexpr int steps = 6;
  for (int k = 0; k < steps; ++k) {
    const StepRecord<2> ra = a->advance();
    const StepRecord<2> rb = b.advance();
    ASSERT_EQ(ra.dt, rb.dt) << "step " << k + 1;
    ASSERT_EQ(ra.ppe_iterations, rb.ppe_iterations) << "step " << k + 1;
    ASSERT_EQ(ra.divergence_max, rb.divergence_max) << "step " << k + 1;
  }
  const ParticleSet<2>& pa = a->particles();
  const ParticleSet<2>& pb = b.particles();
  EXPECT_EQ(pa.id, pb.id);
  EXPECT_TRUE(bit_identical(pa.position, pb.position))
      << "max |dx| " << max_difference(by_id(pa, pa.position), by_id(pb, pb.position));
  EXPECT_TRUE(bit_identical(pa.velocity, pb.velocity))
      << "max |du| " << max_difference(by_id(pa, pa.velocity), by_id(pb, pb.velocity));
  EXPECT_EQ(pa.pressure, pb.pressure);
  EXPECT_EQ(a->bodies()[0].state.centre.y, b.bodies()[0].state.centre.y);
  EXPECT_EQ(a->time(), b.time());
  // The runs did move: the disk has started to sink.
  EXPECT_LT(a->bodies()[0].state.velocity.y, -1e-3);
  std::cout << "[ " << GetParam() << " ] two simulations, " << steps << " steps each, on " << limit.threads()
            << " threads: t = " << a->time() << ", disk v = " << a->bodies()[0].state.velocity.y << "; "
            << seconds_since(start) << " s\n";
}

INSTANTIATE_TEST_SUITE_P(Solvers, TwoSimulations, ::testing::Values("bicgstab-ilut", "bicgstab-amg"),
                         [](const auto& info) { return std::string(info.param).substr(9); });

// ---- c. Reordering by cell changes only the order of sums.
//
// numerics.reorder_interval = 1 reorders every step, 1000 only before the first step (step 0). Every operator
// is a sum over a neighbour row whose order follows the particle order, so the two runs see the same
// equations with sums in another order: rounding. The pressure solve is the exception: an iterative solve
// stops at its tolerance, and its iterates, from the same equations in another order, are not the same
// iterates (rounding changes where BiCGSTAB stops; BoomerAMG's hierarchy depends on the ordering), so the two
// runs differ by what the tolerance leaves. Measured on C100, d/dx = 8, 20 steps (t = 2, u_max 0.13), by
// particle id:
//   bicgstab-amg, ppe_tolerance 1e-12: max |dx| 1.0e-14, max |du| 1.6e-14   (round-off: asserted < 1e-12)
//   bicgstab-amg, ppe_tolerance 1e-8 (the case's): max |dx| 1.9e-11 to 3e-11 (asserted < 1e-9)
//   bicgstab-jacobi, 1e-8: max |dx| 2.9e-9, |du| 1e-8 from step 2 on (300 iterations, counts differ by up to
//   10%): the tolerance's level, not asserted; Jacobi at 1e-12 would take over a minute.
// In both runs step 1 is bit-identical (both reorder at step 0); the body's height agrees to 1e-10.
struct ReorderCase {
  const char* name;
  const char* tolerance;
  double bound;
};

class Reordering : public ::testing::TestWithParam<ReorderCase> {};

TEST_P(Reordering, EveryStepOrOnceAgreeByParticleId) {
  const auto start = std::chrono::steady_clock::now();
  constexpr int steps = 20;
  const std::string tol = std::string("numerics.ppe_tolerance=") + GetParam().tolerance;
  auto every = make_simulation(c100("bicgstab-amg", {"numerics.reorder_interval=1", tol}));
  if (!every) GTEST_SKIP() << "bicgstab-amg is not available in this build";
  Simulation<2> once(c100("bicgstab-amg", {"numerics.reorder_interval=1000", tol}));
  for (int k = 0; k < steps; ++k) {
    const StepRecord<2> re = every->advance();
    const StepRecord<2> ro = once.advance();
    ASSERT_EQ(re.dt_limit, ro.dt_limit) << "step " << k + 1;
  }
  const ParticleSet<2>& pe = every->particles();
  const ParticleSet<2>& po = once.particles();
  const double dx = max_difference(by_id(pe, pe.position), by_id(po, po.position));
  const double du = max_difference(by_id(pe, pe.velocity), by_id(po, po.velocity));
  double u_max = 0.0;
  for (const Vec2& u : po.velocity) u_max = std::max(u_max, norm(u));
  // The order did change: most particles sit at another index in the two runs.
  std::size_t elsewhere = 0;
  for (std::size_t i = 0; i < pe.size(); ++i) elsewhere += pe.id[i] != po.id[i];
  const double dy_body = std::abs(every->bodies()[0].state.centre.y - once.bodies()[0].state.centre.y);
  std::cout << "[ ppe_tolerance " << GetParam().tolerance << " ] reorder every step vs once, " << steps
            << " steps (t = " << once.time() << "): max |dx| " << dx << ", max |du| " << du << " (u_max "
            << u_max << "), body |dy| " << dy_body << "; " << elsewhere << " of " << pe.size()
            << " particles at another index; " << seconds_since(start) << " s\n";
  EXPECT_GT(elsewhere, pe.size() / 10);
  EXPECT_GT(u_max, 1e-2);
  EXPECT_LT(dx, GetParam().bound);
  EXPECT_LT(du, GetParam().bound);
  EXPECT_LT(dy_body, GetParam().bound);
}

INSTANTIATE_TEST_SUITE_P(Tolerances, Reordering,
                         ::testing::Values(ReorderCase{"tight", "1e-12", 1e-12},
                                           ReorderCase{"case", "1e-8", 1e-9}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace isph
