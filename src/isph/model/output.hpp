#pragma once
// What a run writes and when.
#include <optional>

namespace isph {

struct Output {
  double snapshot_interval = 1.0;  // simulated time between VTK snapshots; 0 disables them
  // The paper's observable (Table 2): the first body's first crossing of this height, with t and u_y there,
  // its lateral drift before y = 1, and one more snapshot at the crossing (Figures 3-4). None: a case that is
  // not the paper's has no such line.
  std::optional<double> crossing_height;
  bool plots = true;            // draw plots/ at the end of a run
  int history_bodies = 10;      // history.csv has columns for the first this many bodies
  double bodies_interval = 0.0;  // simulated time between rows of bodies.csv; 0: every step
  double progress_interval = 1.0;  // wall seconds between progress lines on a terminal
  bool checkpoints = true;         // write checkpoints (run/run.hpp; restart/checkpoint_file.hpp)
  double checkpoint_interval = 0.0;  // simulated time between checkpoints; 0: end_time / 4
  double checkpoint_wall_interval = 600.0;  // wall seconds between checkpoints besides; 0: none by the clock
};

}  // namespace isph
