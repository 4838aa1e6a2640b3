// Figures drawn with gnuplot from run data: each figure is a gnuplot script with the data inline, kept
// beside the images (so anyone can restyle it), rendered to PNG (pngcairo), SVG and PDF (pdfcairo). All of
// gso's gnuplot script text is here.
#pragma once

#include <string>
#include <vector>

#include "paper/analysis.h"

namespace gso::paper {

// A gnuplot datablock: "$name << EOD\n rows \nEOD\n".
std::string dataBlock(const std::string& name, const std::vector<std::vector<double>>& columns);

// Writes base.gp and renders base.png, base.svg and base.pdf (size in pixels; the PDF at 100 px per inch);
// each output appears only when complete. Throws UserError if gnuplot is missing or fails.
void plotFigure(const std::string& base, const std::string& data, const std::string& body, int width, int height);

// Per-run mean +- std of a metric, guided beside unguided, with the "all" point; and the traces of the
// first two runs of each group (upper: run 0, lower: run 1), as in the paper's Figs. 3 and 4.
struct RunsFigure {
  std::string title, ylabel, trace_ylabel;
  std::vector<double> guided_mean, guided_std, unguided_mean, unguided_std;
  std::vector<long long> guided_index, unguided_index;                          // run index (0-based) of each mean
  std::vector<std::vector<double>> guided_t, guided_v, unguided_t, unguided_v;  // 2 traces each [min], value
  std::vector<int> trace_runs;  // run indices (0-based, = seed) of the traces; drawn 1-based like the x axis
};
void plotRunsFigure(const std::string& base, const RunsFigure& f);

// Figs. 3 and 4 from two batch directories: the per-run means of `metric` with reward (guided_dir) and
// without (unguided_dir), and the traces of runs 0 and 1 of each.
void plotGroupsFigure(const std::string& guided_dir, const std::string& unguided_dir, Metric metric,
                      const std::string& base);

// A sweep's metric against one grid key (x), mean +- std over each cell's seeds, one line per value of another
// key (by; empty: one line). Every other grid key must have a single value, or be fixed by `where`
// ("key=value", each a value of the grid). Reads DIR/cells.csv, or DIR/barrel_cells.csv for the Barrel's
// measures.
void plotSweepFigure(const std::string& sweep_dir, const std::string& x_key, const std::string& metric,
                     const std::string& by_key, const std::string& base, const std::vector<std::string>& where = {});

// Fig. 2 from the Barrel's run directory and its analysis: x_1, h_1, C and phi in the analysis's window
// (base.*), and phi with the smoothed roll rate over the whole run (base_phi.*).
void plotBarrelFigure(const std::string& run_dir, const BarrelAnalysis& analysis, const std::string& base);

}  // namespace gso::paper
