#pragma once
#include <memory>

#include "isph/pressure/amg_preconditioner.hpp"
#include "isph/pressure/linear_solver.hpp"
#include "isph/pressure/operator_bicgstab.hpp"

#ifdef ISPH_HAVE_HYPRE
#include <mpi.h>

#include "isph/pressure/global_rows.hpp"
#endif

namespace isph {

// BiCGSTAB preconditioned by one BoomerAMG V-cycle (hypre), on this process; throws InputError if isph was
// built without hypre.
std::unique_ptr<LinearSolver> make_hypre_solver(double tolerance, int max_iterations, int amg_reuse,
                                                AmgSmoother smoother, bool keep_setup_matrix);

#ifdef ISPH_HAVE_HYPRE
// The same solve over the ranks of `comm` of a distributed run: each rank gives the rows of its own
// particles with columns in its local numbering, which `rows` renumbers (kept up to date by the caller, who
// owns it; pressure/global_rows.hpp), and b and x of its own rows. Every rank calls solve together.
std::unique_ptr<LinearSolver> make_distributed_hypre_solver(MPI_Comm comm, const GlobalRows& rows, double tolerance,
                                                            int max_iterations, int amg_reuse, AmgSmoother smoother);
// hypre's generic BiCGSTAB on an operator over the ranks of `comm` (operator_bicgstab.hpp): each rank gives
// the operator's and the preconditioner's action on its own unknowns.
std::unique_ptr<OperatorBiCGSTAB> make_distributed_operator_bicgstab(MPI_Comm comm, double tolerance,
                                                                     int max_iterations);
// One BoomerAMG V-cycle over the ranks of `comm` (amg_preconditioner.hpp): each rank gives its own particles'
// rows, `components` unknowns a particle, with columns in its local numbering, which `rows` renumbers.
std::unique_ptr<AmgPreconditioner> make_distributed_amg_preconditioner(MPI_Comm comm, const GlobalRows& rows,
                                                                       int components);
#endif

}  // namespace isph
