#pragma once
// The start of a benchmark's scene: its model and its state some steps after release, built once per key and
// kept for the process. Each benchmark makes a Simulation of its own from it, outside the timed loop, so that
// no benchmark sees what another one did to its scene.
#include <map>
#include <type_traits>
#include <utility>

#include "isph/model/model.hpp"
#include "isph/stepping/simulation.hpp"

template <int D>
struct Start {
  isph::Model<D> model;
  isph::State<D> state;
};

template <class M>
constexpr int dimension_of = 0;
template <int D>
constexpr int dimension_of<isph::Model<D>> = D;

// make_model() builds the scene's model (of dimension D) the first time `key` is asked for; one cache per
// call site.
template <class Key, class MakeModel, int D = dimension_of<std::invoke_result_t<MakeModel>>>
const Start<D>& cached_start(const Key& key, int steps, MakeModel&& make_model) {
  static std::map<Key, Start<D>> starts;
  auto found = starts.find(key);
  if (found == starts.end()) {
    isph::Model<D> c = make_model();
    isph::Simulation<D> sim(c);
    for (int s = 0; s < steps; ++s) sim.advance();
    found = starts.emplace(key, Start<D>{std::move(c), sim.state()}).first;
  }
  return found->second;
}
