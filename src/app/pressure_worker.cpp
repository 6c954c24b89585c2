// isph_pressure_worker: a helper rank of the pressure solve, spawned by an isph run with
// numerics.ppe_ranks > 1 (src/isph/pressure/solver_ranks.hpp). Not meant to be started by hand.
#include "isph/pressure/solver_ranks.hpp"

int main(int argc, char** argv) { return isph::serve_pressure_solves(argc, argv); }
