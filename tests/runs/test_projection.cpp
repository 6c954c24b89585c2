// The incremental projection (numerics.projection = "incremental", docs/decisions.md "Forces on a body that
// moves through its own wake"): the predictor takes the last step's pressure gradient and the PPE gives
// only the increment phi, p^{n+1} = p^n + phi. Its pressure must be the flow's pressure, as the whole
// projection's is: on decaying Taylor-Green vortices (periodic, no walls, L/dx = 30), p = -(cos 4 pi x +
// cos 4 pi y) / 4 exp(-16 pi^2 t / Re) up to a constant. After 40 steps (t = 0.39) both schemes' pressure,
// fitted as a p_exact, has a within 3 % of 1 (measured: 0.9948 whole, 0.9968 incremental), and the rms of
// p - p_exact is within 15 % of the amplitude (0.026 and 0.078: the incremental pressure keeps the local
// errors of the particles that crowd at the stagnation points near t = 0.15, which the whole projection
// forgets the next step). A wrong sign of the predictor's term, or an increment not accumulated, puts a
// far from 1.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

#include "isph/cases/case_file.hpp"
#include "isph/stepping/simulation.hpp"
#include "run_support.hpp"

namespace isph::runs {
namespace {

struct PressureFit {
  double amplitude;  // a of the least-squares fit p - mean(p) = a (p_exact - mean(p_exact))
  double rms;        // rms of p - p_exact (both less their means) over the exact amplitude
};

PressureFit fit_taylor_green_pressure(const Simulation<2>& sim, double re) {
  const auto& p = sim.particles();
  const auto n = static_cast<double>(p.size());
  const double pi = std::numbers::pi, decay = std::exp(-16.0 * pi * pi * sim.time() / re);
  std::vector<double> exact(p.size());
  double mean = 0.0, exact_mean = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    exact[i] = -0.25 * (std::cos(4.0 * pi * p.position[i].x) + std::cos(4.0 * pi * p.position[i].y)) * decay;
    mean += p.pressure[i] / n;
    exact_mean += exact[i] / n;
  }
  double pe = 0.0, ee = 0.0, squares = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double got = p.pressure[i] - mean, want = exact[i] - exact_mean;
    pe += got * want;
    ee += want * want;
    squares += (got - want) * (got - want);
  }
  return {pe / ee, std::sqrt(squares / n) / (0.5 * decay)};
}

TEST(IncrementalProjection, AccumulatesThePressureOfTaylorGreenVortices) {
  const auto case_file = source_dir() / "cases/verification/taylor_green.toml";
  for (const std::string scheme : {"non-incremental", "incremental"}) {
    Simulation<2> sim(read_case_file(case_file, {"numerics.resolution=30", "numerics.projection=" + scheme}));
    for (int s = 0; s < 40; ++s) sim.advance();
    const PressureFit fit = fit_taylor_green_pressure(sim, 100.0);
    std::cout << scheme << ": t = " << sim.time() << ", fitted amplitude " << fit.amplitude << ", rms error "
              << fit.rms << "\n";
    EXPECT_NEAR(fit.amplitude, 1.0, 0.03) << scheme;
    EXPECT_LT(fit.rms, 0.15) << scheme;
  }
}

}  // namespace
}  // namespace isph::runs
