#pragma once
// The numerical choices of a model: kernels, layout, blending, operators, time stepping, solvers. Each choice
// is an enum with its table of names (the case reader, --help and the docs share it).
#include <array>

#include "isph/core/variants.hpp"

namespace isph {

enum class KernelKind { quintic, cubic, wendland_c2 };
enum class Layout { rings, lattice, body_fitted };
enum class Blending { harmonic, arithmetic };                                  // Eq. (8) WHM, Eq. (7) WAM
enum class ViscousOperator { nested, pairwise };                               // notes §4
enum class WallBand { pairwise, nested };                                      // docs/decisions.md
enum class ViscousPreconditioner { stiff_block, amg, jacobi };                          // docs/decisions.md
enum class ViscousStep { explicit_euler, backward_euler };                     // notes §10
enum class Projection { non_incremental, incremental };                        // docs/decisions.md
enum class RigidWeights { uniform, mass };                                     // notes §6
enum class LinearSolverKind { bicgstab_amg, bicgstab_ilut, bicgstab_jacobi };  // notes §8
enum class AmgSmoother { l1_gauss_seidel, symmetric_gauss_seidel };

inline constexpr std::array<Named<KernelKind>, 3> kernel_names{{
    {"quintic", KernelKind::quintic, "quintic spline, support 3h"},
    {"cubic", KernelKind::cubic, "cubic spline, support 2h"},
    {"wendland", KernelKind::wendland_c2, "Wendland C2, support 2h"},
}};
inline constexpr std::array<Named<Layout>, 3> layout_names{{
    {"rings", Layout::rings, "concentric circles about the first body's centre (paper, Fig. 1)"},
    {"lattice", Layout::lattice, "square lattice with spacing dx"},
    {"body_fitted", Layout::body_fitted, "layers parallel to each body's outline in a square lattice"},
}};
inline constexpr std::array<Named<Blending>, 2> blending_names{{
    {"harmonic", Blending::harmonic, "weighted harmonic mean, Eq. (8)"},
    {"arithmetic", Blending::arithmetic, "weighted arithmetic mean, Eq. (7)"},
}};
inline constexpr std::array<Named<ViscousOperator>, 2> viscous_operator_names{{
    {"nested", ViscousOperator::nested, "corrected divergence of mu (grad u + grad u^T), the paper's form"},
    {"pairwise", ViscousOperator::pairwise, "pairwise Laplacian with a pair viscosity (Eq. 19 style)"},
}};
inline constexpr std::array<Named<WallBand>, 2> wall_band_names{{
    {"pairwise", WallBand::pairwise, "rows whose support meets a wall image take the pairwise form (dissipative)"},
    {"nested", WallBand::nested, "the nested form up to the walls (growing modes in the wall band)"},
}};
inline constexpr std::array<Named<ViscousStep>, 2> viscous_step_names{{
    {"explicit", ViscousStep::explicit_euler, "forward Euler in the predictor, Eq. (13), the paper's"},
    {"implicit", ViscousStep::backward_euler, "backward Euler, one matrix-free BiCGSTAB solve per step"},
}};
inline constexpr std::array<Named<Projection>, 2> projection_names{{
    {"non-incremental", Projection::non_incremental,
     "the whole pressure from each step's divergence, Eq. (15), the paper's (Cummins & Rudman)"},
    {"incremental", Projection::incremental,
     "the last step's pressure gradient in the predictor and its increment from the PPE (van Kan 1986)"},
}};
inline constexpr std::array<Named<ViscousPreconditioner>, 3> viscous_preconditioner_names{{
    {"stiff-block", ViscousPreconditioner::stiff_block,
     "the stiff rows (s mu >= h^2) exactly, by sparse LU of their block; the diagonal elsewhere"},
    {"amg", ViscousPreconditioner::amg, "one BoomerAMG V-cycle on the assembled pairwise form (hypre)"},
    {"jacobi", ViscousPreconditioner::jacobi, "the diagonal of the pairwise form"},
}};
inline constexpr std::array<Named<RigidWeights>, 2> rigid_weight_names{{
    {"uniform", RigidWeights::uniform, "plain mean over solid particles, Eq. (9)-(10)"},
    {"mass", RigidWeights::mass, "mass-weighted mean (rho / psi)"},
}};
inline constexpr std::array<Named<LinearSolverKind>, 3> linear_solver_names{{
    {"bicgstab-amg", LinearSolverKind::bicgstab_amg,
     "hypre BiCGSTAB with a BoomerAMG V-cycle as preconditioner"},
    {"bicgstab-ilut", LinearSolverKind::bicgstab_ilut, "Eigen BiCGSTAB with incomplete LU (ILUT)"},
    {"bicgstab-jacobi", LinearSolverKind::bicgstab_jacobi, "Eigen BiCGSTAB with a diagonal preconditioner"},
}};
inline constexpr std::array<Named<AmgSmoother>, 2> amg_smoother_names{{
    {"symmetric-gauss-seidel", AmgSmoother::symmetric_gauss_seidel,
     "one symmetric hybrid Gauss-Seidel sweep down and one up"},
    {"l1-gauss-seidel", AmgSmoother::l1_gauss_seidel,
     "one forward l1-Gauss-Seidel sweep down the V-cycle and one backward sweep up (half the smoothing)"},
}};

struct Numerics {
  double resolution = 18.0;             // particles per unit length (per diameter of a unit disk), d/dx
  Layout layout = Layout::body_fitted;  // the paper's cases ask for rings
  double ring_offset = 0.5;  // ring radii (k - offset) dx; 0.5 is the default, 0 the paper's "10 circles"
  KernelKind kernel = KernelKind::quintic;       // derivatives and psi
  KernelKind colour_kernel = KernelKind::cubic;  // colour function, Eq. (6)
  double h_over_dx = 1.0;
  Blending viscosity_blending = Blending::harmonic;
  Blending density_blending = Blending::harmonic;
  ViscousOperator viscous_operator = ViscousOperator::nested;
  WallBand viscous_wall_band = WallBand::pairwise;  // of the nested form (docs/decisions.md)
  ViscousStep viscous_step = ViscousStep::explicit_euler;
  Projection projection = Projection::non_incremental;
  ViscousPreconditioner viscous_preconditioner = ViscousPreconditioner::stiff_block;  // of the implicit step
  int viscous_block_size = 3000;  // the most particles in the stiff block (stiff-block preconditioner)
  double viscous_tolerance = 1e-8;  // relative residual of the implicit viscous solve
  int viscous_max_iterations = 500;
  RigidWeights rigid_weights = RigidWeights::uniform;
  double cfl = 0.25;           // dt <= cfl h / u_max
  double force_number = 0.25;  // dt <= force_number sqrt(h / |f|max)
  double dt_max = 0.1;
  double dt_min = 1e-7;       // a step below this is a failure
  bool viscous_limit = true;  // dt <= viscous_number rho h^2 Re / mu over fluid particles (explicit step)
  double viscous_number = 0.125;
  double shifting = 0.06;            // beta of Xu et al. (2009)
  double density_relaxation = 0.0;  // alpha of the pressure source's density term; 0: the paper's
  double end_time = 40.0;
  double laplacian_eta2 = 0.01;  // eta^2 / h^2 of Eq. (20) (notes §4)
  double tensor_det_min = 0.6;   // det a below this: a = I (notes §4 say 0.05; docs/decisions.md)
  double max_velocity = 10.0;    // u_max above this is a runaway
  LinearSolverKind ppe_solver = LinearSolverKind::bicgstab_amg;
  double ppe_tolerance = 1e-8;
  int ppe_max_iterations = 2000;
  int ppe_amg_reuse = 20;     // steps one BoomerAMG hierarchy may serve (1: a new one every step)
  AmgSmoother ppe_smoother = AmgSmoother::symmetric_gauss_seidel;  // of the BoomerAMG V-cycle (docs/performance.md)
  int reorder_interval = 20;  // steps between reorderings of particles by cell
  int max_steps = 0;          // 0: no limit
  double memory_limit = 0.0;  // GiB a run may take (stepping/run_size.hpp); 0: what the machine has free
};

}  // namespace isph
