// The paper's two Sphere claims (Figs. 3 and 4) as one table: what `gso reproduce` compares and checks, and
// what its report says of each. reproduce.cpp checks the criterion and writes it with the claim into
// summary.json; report.cpp states both from there, so a criterion changed here changes the check and the report
// together.
#pragma once

#include <array>

#include "paper/analysis.h"

namespace gso::paper {

struct SphereClaim {
  const char* figure;       // the key in summary.json and the figure's file name: "fig3"
  const char* title;        // the report's section: "Fig. 3: speed reward"
  const char* guided_dir;   // the guided group's directory in a reproduction; the unguided group is shared
  const char* scene;        // its scene file
  Metric metric;            // what is compared, per run
  const char* metric_text;  // that measure in words, for summary.json
  const char* symbol;       // ... and as the report writes it: "|v|"
  const char* unit;         // "m/s"
  const char* claim;        // the paper's claim, in the report's words
  const char* paper_ratio;  // what the paper says of the ratio
  double min_ratio;         // the criterion: guided / unguided mean >= min_ratio ...
  double max_p;             // ... and Welch's p < max_p
};

inline const std::array<SphereClaim, 2>& sphereClaims() {
  static const std::array<SphereClaim, 2> claims{{
      {"fig3", "Fig. 3: speed reward", "fig3_speed", "fig3_speed.yaml", Metric::MeanSpeed,
       "mean speed |v| [m/s] per run", "|v|", "m/s", "guided runs about twice as fast", "about 2", 1.8, 0.01},
      {"fig4", "Fig. 4: spin reward", "fig4_spin", "fig4_spin.yaml", Metric::MeanAbsOmegaZ,
       "mean |omega_z| [rad/s] per run", "|ω_z|", "rad/s", "nearly all guided runs spin fast; unguided rarely",
       "\"tremendous\"", 3.0, 0.01},
  }};
  return claims;
}

}  // namespace gso::paper
