#pragma once
#include <memory>

#include "isph/pressure/linear_solver.hpp"

namespace isph {

// BiCGSTAB preconditioned by one BoomerAMG V-cycle (hypre), on `ranks` MPI ranks (1: this process only);
// throws InputError if isph was built without hypre.
std::unique_ptr<LinearSolver> make_hypre_solver(double tolerance, int max_iterations, int amg_reuse, int ranks,
                                                AmgSmoother smoother, bool keep_setup_matrix);

}  // namespace isph
