// `gso analyse sphere DIR`: the measures of the Sphere study (bench/sphere-study, docs/results/sphere-study).
// DIR holds one directory per cell of the study, named by the script; each cell holds `gso batch` directories
// named by their group:
//   calibration   unguided runs (seeds 100-109) from which the paper's rule sets the reward scale S;
//   unguided      the runs every guided group of the cell is compared with;
//   speed_*       runs guided by a speed reward, compared with `unguided` by mean |v|;
//   spin_*        runs guided by a spin reward, compared with `unguided` by mean |w_z|.
// Writes DIR/sphere_runs.csv (one row per run) and DIR/sphere_cells.csv (one row per group of each cell: its
// means, and for a guided group the ratio to the unguided mean with Welch's p and Hedges' g from stats.h).
#pragma once

#include <string>

namespace gso::paper {

// Returns the number of runs read. Throws UserError naming the directory when a cell has no `unguided`
// group or a group holds a run that is not complete.
long long writeSphereStudyTables(const std::string& dir);

}  // namespace gso::paper
