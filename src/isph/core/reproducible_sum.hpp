#pragma once
// Sums over the ranks of a distributed run that do not depend on how the terms are dealt out to the ranks,
// nor on their order: each term is pre-rounded to a fixed point of its component, 2^-e with e set by the
// largest |term| on every rank (so that 2^31 terms fit 126 bits), and added as a 128-bit integer, whose sum
// is exact and so the same in any order; the total is rounded to a double once. The integer "reproducible
// sums" of climate codes (CESM's shr_reprosum; Demmel & Nguyen's pre-rounding). Terms below 2^-94 of the
// largest are lost, far below a double's own rounding of the sum. Two passes over the terms, two exchanges.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include "isph/core/over_ranks.hpp"
#include "isph/core/parallel.hpp"

namespace isph {

// sums[b] = the sum of the terms visit(b, add) gives add (each a Sums, a struct of doubles), over every
// rank's, the same bits on every rank and for every partition. Every rank calls it with the same count.
template <class Sums, class Visit>
void reproducible_sums(const OverRanks& ranks, std::vector<Sums>& sums, Visit&& visit) {
  static_assert(std::is_trivially_copyable_v<Sums> && sizeof(Sums) % sizeof(double) == 0);
  constexpr std::size_t K = sizeof(Sums) / sizeof(double);
  const std::size_t n = sums.size();
  auto components = [](const Sums& term, double* v) { std::memcpy(v, &term, sizeof(Sums)); };
  std::vector<double> largest(n * K, 0.0);
  for (std::size_t b = 0; b < n; ++b)
    visit(b, [&](const Sums& term) {
      double v[K];
      components(term, v);
      for (std::size_t k = 0; k < K; ++k) largest[b * K + k] = std::max(largest[b * K + k], std::abs(v[k]));
    });
  ranks.max_in_place(largest);
  std::vector<int> exponent(n * K, 0);  // the fixed point of each component: 2^-exponent
  for (std::size_t c = 0; c < n * K; ++c)
    if (largest[c] > 0.0 && std::isfinite(largest[c])) exponent[c] = 94 - std::ilogb(largest[c]);
  std::vector<Int128> total(n * K, 0);
  for (std::size_t b = 0; b < n; ++b)
    visit(b, [&](const Sums& term) {
      double v[K];
      components(term, v);
      for (std::size_t k = 0; k < K; ++k)
        total[b * K + k] += static_cast<Int128>(std::ldexp(v[k], exponent[b * K + k]));
    });
  ranks.sum_in_place(total);
  for (std::size_t b = 0; b < n; ++b) {
    double v[K];
    for (std::size_t k = 0; k < K; ++k) {
      const std::size_t c = b * K + k;
      v[k] = std::isfinite(largest[c]) ? std::ldexp(static_cast<double>(total[c]), -exponent[c])
                                       : std::numeric_limits<double>::quiet_NaN();  // a NaN term: the sum's
    }
    std::memcpy(static_cast<void*>(&sums[b]), v, sizeof(Sums));
  }
}

// The sum of f(i) over the particles [0, n) of every rank: sum_over's on one process (no ranks, its bits
// kept), reproducible over the ranks of a distributed run.
template <class F>
double sum_over_particles(const OverRanks* ranks, std::size_t n, F&& f) {
  if (!ranks) return sum_over(n, f);
  std::vector<double> sum(1);
  reproducible_sums(*ranks, sum, [&](std::size_t, auto&& add) {
    for (std::size_t i = 0; i < n; ++i) add(f(i));
  });
  return sum[0];
}

}  // namespace isph
