#pragma once
// A checkpoint: the whole state a run continues from (restart/resume.hpp), in one HDF5 file that standard
// tools read (h5dump, h5py). Its layout:
//   a 512-byte user block, which HDF5 skips: "isph checkpoint", the format version, the file's length in
//     bytes and the zlib CRC-32 of every byte after the block, each on its own line; all are checked
//     before HDF5 is given the file, so that a truncated or damaged file is refused, never parsed;
//   attributes of /: format, dimension (2 or 3; a file without it is 2D), case_name, time, step, pinned_id;
//   /case/keys, /case/values: the case as run (cases/case_file.hpp model_listing), /case/overrides: the
//     --set of the run and of its resumes, each a fixed-length text of one line per entry;
//   /particles/<field>: every ParticleSet field (vector fields n x D);
//   /bodies/state: one row (x, y, u, v, theta, omega) per body;
//   /solver/row_start, column, value, solves_on_hierarchy, fresh_iterations: the pressure solver's memory;
//   /run/<name>: each value of RunProgress as a 1-D array of doubles.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "isph/pressure/linear_solver.hpp"
#include "isph/restart/run_progress.hpp"
#include "isph/stepping/state.hpp"

namespace isph {

inline constexpr int checkpoint_format = 2;  // 2: the particle field div_tau

// The checkpoints of a run folder, and the name of the one written at a step (names sort by step).
std::filesystem::path checkpoint_folder(const std::filesystem::path& run_directory);
std::filesystem::path checkpoint_name(std::int64_t step);

// What a checkpoint says of the case it was written by.
struct CaseOfRun {
  std::string name;
  std::vector<std::pair<std::string, std::string>> listing;  // key, value as the case file writes it
  std::vector<std::string> overrides;                        // "key=value", in the order applied
};

// One rank's share of a checkpoint in a run on several MPI ranks (the ranks of MPI_COMM_WORLD, the run's):
// `part` of `parts`. Written by all ranks together into one file (HDF5's MPI-IO driver; docs/decisions.md,
// "Checkpoints over ranks"), each rank's own particles in rank order; read back by any number of ranks, each
// the rows [part N / parts, (part + 1) N / parts). One process: the whole, part 0 of 1.
struct CheckpointShare {
  int part = 0;
  int parts = 1;
};

template <int D = 2>
struct Checkpoint {
  CaseOfRun case_of;
  State<D> state;
  SolverMemory solver;
  RunProgress progress;
};

// Writes path atomically: PATH.tmp is written, synced to the disk and renamed over PATH, so that a
// checkpoint is either complete or absent. The parts are written where they stand (nothing is copied);
// solver may be nullptr (a solver without memory). std::runtime_error naming the path where it cannot be
// written. With a share of several parts every rank calls it alike with its own particles; what is one for
// the run (the case, the bodies, the clock, the run's progress) is rank 0's, which also seals and renames.
template <int D>
void write_checkpoint(const std::filesystem::path& path, const CaseOfRun& case_of, const State<D>& state,
                      const SolverMemory* solver, const RunProgress& progress, CheckpointShare share = {});

// Reads one back, or a share of its particles (then without the pressure solver's memory, which is of the
// whole). InputError naming the file and why it is refused: not an isph checkpoint, truncated, corrupt (its
// checksum), another format version, of another dimension than D, or contents that do not fit together.
template <int D = 2>
Checkpoint<D> read_checkpoint(const std::filesystem::path& path, CheckpointShare share = {});

// The dimension of the run that wrote a checkpoint (2 or 3), the file's seal checked first; InputError as
// read_checkpoint.
int checkpoint_dimension(const std::filesystem::path& path);

// Writes the user block of a checkpoint's bytes (its length and CRC-32) as write_checkpoint seals a file:
// what lets the fuzz target of the reader reach past the seal. Bytes shorter than the block are left.
void seal_checkpoint(std::string& bytes);

}  // namespace isph
