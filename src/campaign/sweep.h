// A sweep: the cartesian product of a grid of parameter values, each cell a batch of the same N seeds, with
// tidy tables over all runs and cells. It runs through runBatches (batch.h), so it resumes, shards and merges
// exactly as a batch does.
//
// Layout of DIR:
//   sweep.json            the scene file, overrides, grid, runs, seed0 and the cells (refused when changed)
//   KEY=VALUE[,KEY=VALUE]/ one batch directory per cell, named from its values in grid order
//   runs.csv              one row per run: the grid values, cell, run, seed, status and the run's metrics
//   cells.csv             one row per cell and metric: the grid values, metric, n, mean, std
#pragma once

#include <map>
#include <string>
#include <vector>

#include "campaign/batch.h"
#include "store/records.h"

namespace gso::campaign {

// A grid key and its values as typed; each value is validated like --set key=value.
using store::GridAxis;

// Parses "key=v1,v2,..."; throws UserError naming the flag and the text.
GridAxis parseGridAxis(const std::string& text);

struct SweepOptions {
  std::string scene_file;
  std::vector<std::string> overrides;  // applied before the grid's values
  std::vector<GridAxis> grid;
  long long runs = 0;  // seeds seed0 .. seed0+runs-1 in every cell
  long long seed0 = 0;
  int jobs = 0;
  std::string out_dir;
  bool progress = false;
  Shard shard;  // over all runs of all cells, cell by cell in grid order
};

using store::SweepCell;

struct SweepResult {
  long long cells = 0, complete = 0, failed = 0, kept = 0, busy = 0;
  bool summarised = false;  // every cell's summaries, runs.csv and cells.csv were written
};

// The cells in order (the last grid key varies fastest), after every check that needs no scene.
std::vector<SweepCell> sweepCells(const std::vector<GridAxis>& grid);

// Every check runSweep makes before it writes anything: the grid, each value on its own (the error names it),
// each cell's batch, an existing sweep.json. Throws UserError.
void validateSweep(const SweepOptions& options);

// Validates, then runs this shard's runs; a whole sweep with every run done writes the tables.
SweepResult runSweep(const SweepOptions& options);

// The sweep recorded in dir/sweep.json; throws UserError when there is none.
SweepOptions readSweepRecord(const std::string& dir);

// Writes every cell's summaries and the sweep's tables once every run is done; throws IncompleteError naming
// the missing runs otherwise, and writes nothing.
SweepResult mergeSweep(const std::string& dir);
// Throws IncompleteError listing every run of the sweep `o` (as readSweepRecord reads it) that is neither complete
// nor failed: what gso merge refuses to summarise, and what a study of the sweep must not skip unnamed.
void requireCompleteSweep(const SweepOptions& o);

}  // namespace gso::campaign
