#pragma once
// The BoomerAMG set-up isph uses as the preconditioner of its pressure solve (one V-cycle, HMIS
// coarsening, extended+i interpolation, hybrid symmetric Gauss-Seidel), for the solver and for the
// benchmark that runs hypre on several MPI ranks. Only where isph is built with hypre.
#include <HYPRE_parcsr_ls.h>

namespace isph {

HYPRE_Solver make_amg_preconditioner();

}  // namespace isph
