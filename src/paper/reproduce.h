// `gso reproduce`: the paper's experiments (Figs. 2-4) through the resumable batch runner, then the measures
// of analysis.h, the figures of figures.h (drawn from the run data), videos of typical runs, and report.h's
// report that sets the paper's claims beside the measurements. This file only orchestrates them.
#pragma once

#include <optional>
#include <string>

namespace gso::render {
struct VideoApi;
}

namespace gso::paper {

struct ReproduceOptions {
  bool quick = false;                     // 4 + 4 runs of 10 minutes (full scale: 20 + 20 of 60 minutes)
  std::optional<long long> runs;          // per group; unset: 20 (quick: 4)
  std::optional<double> duration;         // [s] per Sphere run; unset: 3600 (quick: 600)
  std::optional<double> barrel_duration;  // [s]; unset: 1200 (quick: 600)
  int jobs = 0;                           // worker threads; 0: all cores
  std::string out_dir = "outputs/paper";
  std::string scenes_dir;  // where fig3_speed.yaml etc. live
  // Films a typical guided and unguided run with it (the loaded video module); none: no videos.
  const render::VideoApi* video = nullptr;
};

// Redraws one figure (fig2, fig3, fig4) from the runs of an earlier reproduce in `in_dir`, as
// out_base.png, .svg and .gp (fig2 also out_base_phi.*).
void drawFigure(const std::string& name, const std::string& in_dir, const std::string& out_base);

// Returns the number of failed runs. Throws UserError for bad options or missing tools (gnuplot).
long long reproducePaper(const ReproduceOptions& options);

}  // namespace gso::paper
