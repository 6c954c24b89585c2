// The time-step limits of notes §10 (choose_time_step) and the first crossing of a height by body 0
// (CrossingTracker, notes §6), on hand-made inputs.
//
// Time step: dt = min(cfl h / u_max, force_number sqrt(h / |f|max), dt_max[, viscous_number (rho/mu)_min h^2
// Re]); the smallest limit is reported by name with the value of its formula. The bounds below are chosen so
// that the selected limit is smaller than the others by at least a factor 2, so the name is unambiguous; the
// value is compared with the formula evaluated here (same operations: equal to 1 ulp).
//
// Crossing: with y and v linear in t between two observations, the linear interpolation of Table 2's
// "t and u_y at y = 6" is exact up to rounding (1e-12 here).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include "isph/run/run.hpp"
#include "isph/stepping/time_step.hpp"

namespace isph {
namespace {

constexpr double kH = 1.0 / 12.0, kRe = 39.1;

Numerics numerics(bool viscous_limit = false) {
  Numerics n;
  n.cfl = 0.25;
  n.force_number = 0.25;
  n.dt_max = 0.1;
  n.viscous_limit = viscous_limit;
  n.viscous_number = 0.125;
  return n;
}

StepBounds bounds(double u_max, double force_max, double rho_over_mu_min = 1.0) {
  StepBounds b;
  b.u_max = u_max;
  b.force_max = force_max;
  b.fluid_rho_over_mu_min = rho_over_mu_min;
  return b;
}

double cfl_formula(const Numerics& n, const StepBounds& b) { return n.cfl * kH / b.u_max; }
double force_formula(const Numerics& n, const StepBounds& b) {
  return n.force_number * std::sqrt(kH / b.force_max);
}
double viscous_formula(const Numerics& n, const StepBounds& b) {
  return n.viscous_number * b.fluid_rho_over_mu_min * kH * kH * kRe;
}

// The four candidates at these bounds, for the messages.
std::string candidates(const Numerics& n, const StepBounds& b) {
  return "cfl " + std::to_string(cfl_formula(n, b)) + ", force " + std::to_string(force_formula(n, b)) +
         ", dt_max " + std::to_string(n.dt_max) + ", viscous " + std::to_string(viscous_formula(n, b));
}

// At each of these bounds the limit `name` is chosen, with the value of its formula.
template <class Formula>
void expect_chosen(const Numerics& n, std::initializer_list<StepBounds> all, std::string_view name,
                   Formula&& formula) {
  for (const StepBounds& b : all) {
    const TimeStep dt = choose_time_step(n, kH, kRe, b);
    EXPECT_EQ(dt.limit, name) << candidates(n, b);
    EXPECT_DOUBLE_EQ(dt.dt, formula(n, b)) << candidates(n, b);
  }
}

TEST(TimeStep, CflWhenItIsTheSmallest) {
  const auto n = numerics();
  // cfl 0.25/12/2 = 0.0104; force 0.25 sqrt(1/12/0.2) = 0.161; dt_max 0.1.
  expect_chosen(n, {bounds(2.0, 0.2), bounds(0.5, 0.0), bounds(7.3, 0.01)}, "cfl", cfl_formula);
  // The CFL number is the case's: doubling it doubles the step.
  auto n2 = n;
  n2.cfl = 0.5;
  EXPECT_DOUBLE_EQ(choose_time_step(n2, kH, kRe, bounds(2.0, 0.2)).dt,
                   2.0 * choose_time_step(n, kH, kRe, bounds(2.0, 0.2)).dt);
}

TEST(TimeStep, ForceWhenItIsTheSmallest) {
  const auto n = numerics();
  // force_max 10: 0.25 sqrt(1/120) = 0.0228; cfl at u_max 0.5: 0.0417; at u_max 0: none.
  expect_chosen(n, {bounds(0.5, 10.0), bounds(0.0, 10.0), bounds(0.0, 2.0)}, "force", force_formula);
  auto n2 = n;
  n2.force_number = 0.125;
  EXPECT_DOUBLE_EQ(choose_time_step(n2, kH, kRe, bounds(0.0, 10.0)).dt,
                   0.5 * choose_time_step(n, kH, kRe, bounds(0.0, 10.0)).dt);
}

TEST(TimeStep, DtMaxWhenItIsTheSmallest) {
  const auto n = numerics();
  // The paper's case at rest: u_max 0 and |f|max 0.2 give force 0.161 > dt_max 0.1.
  for (const auto& b : {bounds(0.0, 0.2), bounds(0.1, 0.2), bounds(0.0, 0.0)}) {
    const TimeStep dt = choose_time_step(n, kH, kRe, b);
    EXPECT_EQ(dt.limit, "dt_max") << candidates(n, b);
    EXPECT_EQ(dt.dt, n.dt_max) << candidates(n, b);
  }
  auto n2 = n;
  n2.dt_max = 0.003;
  EXPECT_EQ(choose_time_step(n2, kH, kRe, bounds(2.0, 0.2)).limit, "dt_max");
  EXPECT_EQ(choose_time_step(n2, kH, kRe, bounds(2.0, 0.2)).dt, 0.003);
}

TEST(TimeStep, ViscousOnlyWhenTheLimitIsSwitchedOn) {
  // WAM next to the body: rho/mu = 1/16 gives 0.125/16 h^2 Re = 0.00212, below cfl 0.0104 and force 0.161.
  const auto b = bounds(2.0, 0.2, 1.0 / 16.0);
  const TimeStep on = choose_time_step(numerics(true), kH, kRe, b);
  EXPECT_EQ(on.limit, "viscous") << candidates(numerics(true), b);
  EXPECT_DOUBLE_EQ(on.dt, viscous_formula(numerics(true), b));
  const TimeStep off = choose_time_step(numerics(false), kH, kRe, b);
  EXPECT_EQ(off.limit, "cfl") << "the viscous limit is off by default (notes §10)";
  EXPECT_DOUBLE_EQ(off.dt, cfl_formula(numerics(false), b));
  // Switched on but not the smallest: the others still win.
  const auto loose = bounds(2.0, 0.2, 100.0);  // viscous 0.85
  EXPECT_EQ(choose_time_step(numerics(true), kH, kRe, loose).limit, "cfl");
  // The limit scales with Re and h^2.
  EXPECT_DOUBLE_EQ(choose_time_step(numerics(true), kH, 2.0 * kRe, b).dt, 2.0 * on.dt);
  EXPECT_DOUBLE_EQ(choose_time_step(numerics(true), 0.5 * kH, kRe, bounds(0.0, 0.0, 1.0 / 16.0)).dt,
                   0.25 * on.dt);
}

TEST(TimeStep, TheImplicitViscousStepNeedsNoViscousLimit) {
  auto n = numerics(true);
  const auto b = bounds(2.0, 0.2, 1.0 / 16.0);  // viscous 0.00212 would win, as above
  n.viscous_step = ViscousStep::backward_euler;
  EXPECT_EQ(choose_time_step(n, kH, kRe, b).limit, "cfl");
}

TEST(TimeStep, ZeroSpeedGivesNoCflLimit) {
  // With u_max = 0 the CFL limit is infinite, not a NaN or a zero step: the other limits decide, and with
  // dt_max huge and no force the step is dt_max itself.
  auto n = numerics();
  n.dt_max = 1e6;
  const TimeStep dt = choose_time_step(n, kH, kRe, bounds(0.0, 0.0));
  EXPECT_EQ(dt.limit, "dt_max");
  EXPECT_EQ(dt.dt, 1e6);
  const TimeStep forced = choose_time_step(n, kH, kRe, bounds(0.0, 0.2));
  EXPECT_EQ(forced.limit, "force");
  EXPECT_TRUE(std::isfinite(forced.dt));
}

// ---- CrossingTracker

// y(t) and v(t) linear in t, observed at irregular times.
struct Linear {
  double y0, vy, v0, a;  // y = y0 + vy t, v = v0 + a t
  double y(double t) const { return y0 + vy * t; }
  double v(double t) const { return v0 + a * t; }
};

TEST(CrossingTracker, InterpolationIsExactForLinearMotion) {
  // y = 8 - 0.5 t crosses 6 at t = 4; v = -0.1 - 0.2 t is -0.9 there.
  const Linear m{8.0, -0.5, -0.1, -0.2};
  CrossingTracker tracker;
  const std::vector<double> times = {0.0, 0.37, 1.1, 2.05, 3.3, 3.71, 4.52, 5.0, 6.6};
  for (double t : times) tracker.observe(t, m.y(t), m.v(t));
  ASSERT_TRUE(tracker.t.has_value());
  ASSERT_TRUE(tracker.v.has_value());
  EXPECT_NEAR(*tracker.t, 4.0, 1e-12);
  EXPECT_NEAR(*tracker.v, -0.9, 1e-12);

  // Another height, and a crossing right after the first observation.
  CrossingTracker low;
  low.height = 7.9;
  for (double t : times) low.observe(t, m.y(t), m.v(t));
  ASSERT_TRUE(low.t.has_value());
  EXPECT_NEAR(*low.t, 0.2, 1e-12);
  EXPECT_NEAR(*low.v, m.v(0.2), 1e-12);
}

TEST(CrossingTracker, LandingExactlyOnTheHeightIsTheCrossing) {
  CrossingTracker tracker;
  tracker.observe(0.0, 7.0, 0.0);
  tracker.observe(1.0, 6.0, -0.3);
  ASSERT_TRUE(tracker.t.has_value());
  EXPECT_EQ(*tracker.t, 1.0);
  EXPECT_EQ(*tracker.v, -0.3);
}

TEST(CrossingTracker, OnlyTheFirstDownwardCrossingCounts) {
  CrossingTracker tracker;
  // Down through 6 between t = 1 and 2 (at t = 1.25), back up above it, down again between t = 4 and 5.
  const double t[] = {0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0};
  const double y[] = {7.0, 6.5, 4.5, 5.5, 6.5, 5.0, 3.0};
  const double v[] = {0.0, -0.2, -0.6, 0.3, 0.1, -0.4, -0.5};
  for (int k = 0; k < 7; ++k) tracker.observe(t[k], y[k], v[k]);
  ASSERT_TRUE(tracker.t.has_value());
  EXPECT_NEAR(*tracker.t, 1.25, 1e-12);
  EXPECT_NEAR(*tracker.v, -0.2 + 0.25 * (-0.6 + 0.2), 1e-12);
}

TEST(CrossingTracker, AStartBelowTheHeightNeverCounts) {
  // Released below the height and staying there: no crossing, whatever the steps.
  CrossingTracker below;
  for (double t : {0.0, 0.5, 1.0, 2.0}) below.observe(t, 5.0 - t, -1.0);
  EXPECT_FALSE(below.t.has_value());
  EXPECT_FALSE(below.v.has_value());
  // Released exactly at the height and going down: not a crossing from above (y0 > height is required).
  CrossingTracker at;
  at.observe(0.0, 6.0, 0.0);
  at.observe(1.0, 5.0, -1.0);
  EXPECT_FALSE(at.t.has_value());
  // Rising through the height is not a downward crossing.
  CrossingTracker rising;
  rising.observe(0.0, 5.0, 0.0);
  rising.observe(1.0, 7.0, 2.0);
  EXPECT_FALSE(rising.t.has_value());
  // The first observation alone never counts, even where the zero-initialised "previous" state would look
  // like a crossing (height below 0, first y below it).
  CrossingTracker first;
  first.height = -1.0;
  first.observe(0.0, -2.0, 0.0);
  EXPECT_FALSE(first.t.has_value());
}

}  // namespace
}  // namespace isph
