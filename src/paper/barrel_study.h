// `gso analyse barrel DIR`: the measures of analysis.h (store::barrelMetrics) for every complete run of a sweep over
// Barrel scenes. DIR/barrel_runs.csv has one row per run and DIR/barrel_cells.csv n, mean and std per cell and measure,
// in cells.csv's layout, so `gso figure sweep` draws them. A run without sustained rolling counts the run's duration as
// its time to it (censored); a measure a run does not have (the regularity with fewer than three reversals) is left
// empty and out of the cell's statistics.
#pragma once

#include <string>
#include <vector>

namespace gso::paper {

// Returns the number of runs analysed. Throws UserError when DIR holds no sweep.
long long writeBarrelStudyTables(const std::string& dir);

}  // namespace gso::paper
