#pragma once
// The loop drivers: what one particle computes is a function of i; how the loop runs lives here only.
#include <omp.h>

#include <cstddef>
#include <limits>
#include <utility>

namespace isph {

// The threads a parallel loop runs on, and which of them runs the current iteration (for per-thread
// scratch storage).
inline int thread_count() { return omp_get_max_threads(); }
inline int thread_index() { return omp_get_thread_num(); }
// Put the pool's idle threads to sleep now: after a parallel loop they spin for some milliseconds, which
// takes a core from another process that needs it at once (the helper ranks of the pressure solve).
inline void release_idle_threads() { omp_pause_resource_all(omp_pause_soft); }

template <class F>
void for_each_particle(std::size_t n, F&& f) {
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) f(i);
}

// A loop over items of uneven cost (bodies, pairs of bodies): each item's work stays on one thread, so that
// it sums in the same order however many threads there are; fewer than `parallel_from` items run without a
// parallel region.
template <class F>
void for_each_item(std::size_t n, F&& f, std::size_t parallel_from) {
#pragma omp parallel for schedule(dynamic, 4) if (n >= parallel_from)
  for (std::size_t k = 0; k < n; ++k) f(k);
}

// A loop over rigid bodies (each body's reduction over its particles on one thread; one body: serial).
template <class F>
void for_each_body(std::size_t n, F&& f) {
  for_each_item(n, std::forward<F>(f), 2);
}

template <class F>
double max_over(std::size_t n, F&& f) {
  double m = -std::numeric_limits<double>::infinity();
#pragma omp parallel for schedule(static) reduction(max : m)
  for (std::size_t i = 0; i < n; ++i) {
    const double v = f(i);
    m = v > m ? v : m;
  }
  return m;
}

template <class F>
double min_over(std::size_t n, F&& f) {
  return -max_over(n, [&f](std::size_t i) { return -f(i); });
}

// A sum whose rounding does not depend on scheduling: each thread sums its static block of i, and the
// blocks' sums are added in thread order (an OpenMP reduction adds them in the order the threads finish),
// so that a run and its resumed copy agree to the bit at the same thread count.
template <class F>
double sum_over(std::size_t n, F&& f) {
  double s = 0.0;
#pragma omp parallel
  {
    double block = 0.0;
#pragma omp for schedule(static) nowait
    for (std::size_t i = 0; i < n; ++i) block += f(i);
#pragma omp for ordered schedule(static, 1)
    for (int t = 0; t < omp_get_num_threads(); ++t) {
#pragma omp ordered
      s += block;
    }
  }
  return s;
}

}  // namespace isph
