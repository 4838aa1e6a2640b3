// The paper's experiments as one table: the scenes `gso reproduce` runs, where their runs go, what is compared
// and by which criterion, and the paper's claim in its words. reproduce.cpp runs and checks them and writes the
// criteria with the claims into summary.json (store::PaperSummary); report.cpp states both from there and lists
// the sections from this table, so a criterion changed here changes the check and the report together.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "store/metrics.h"

namespace gso::paper {

// A group of Sphere runs: a batch of the reproduction.
struct SphereGroup {
  const char* dir;    // its directory in a reproduction
  const char* scene;  // its scene file, in the scenes directory
};

// The runs every guided group is compared with (Figs. 3 and 4 share them, as in the paper).
inline constexpr SphereGroup kUnguided{"unguided", "sphere_unguided.yaml"};

// A claim of the paper about the Sphere (Figs. 3 and 4): its guided group against kUnguided.
struct SphereClaim {
  const char* figure;          // the key in summary.json and the figure's file name: "fig3"
  const char* title;           // the report's section: "Fig. 3: speed reward"
  SphereGroup guided;          // the guided group
  store::Metric metric;        // what is compared, per run (its symbol and unit: the metric table)
  const char* metric_text;     // that measure in words, for summary.json
  const char* claim;           // the paper's claim, in the report's words
  const char* paper_ratio;     // what the paper says of the ratio
  const char* paper_spinning;  // what the paper says of the time spent spinning (Metric::SpinFraction)
  double min_ratio;            // the criterion: guided / unguided mean >= min_ratio ...
  double max_p;                // ... and Welch's p < max_p
  const char* video;           // the name of the typical run's clip
};

inline const std::array<SphereClaim, 2>& sphereClaims() {
  static const std::array<SphereClaim, 2> claims{{
      {"fig3",
       "Fig. 3: speed reward",
       {"fig3_speed", "fig3_speed.yaml"},
       store::Metric::MeanSpeed,
       "mean speed |v| [m/s] per run",
       "guided runs about twice as fast",
       "about 2",
       "—",
       1.8,
       0.01,
       "speed_guided"},
      {"fig4",
       "Fig. 4: spin reward",
       {"fig4_spin", "fig4_spin.yaml"},
       store::Metric::MeanAbsOmegaZ,
       "mean |omega_z| [rad/s] per run",
       "nearly all guided runs spin fast; unguided rarely",
       "\"tremendous\"",
       "guided: nearly all spin fast; unguided: \"in a normal setup rarely performs spinning motion\"",
       3.0,
       0.01,
       "spin_guided"},
  }};
  return claims;
}

// The keys of the claims in summary.json, for its reader.
inline std::vector<std::string> sphereClaimKeys() {
  std::vector<std::string> keys;
  for (const SphereClaim& c : sphereClaims()) keys.emplace_back(c.figure);
  return keys;
}

// The Barrel's sweep (Fig. 2): one run, analysed by BarrelRule (analysis.h).
struct BarrelExperiment {
  const char* figure;  // "fig2"
  const char* title;   // the report's section
  const char* dir;     // its directory in a reproduction
  const char* scene;   // its scene file
};
inline constexpr BarrelExperiment kBarrel{"fig2", "Fig. 2: the Barrel's sweep", "fig2_barrel", "fig2_barrel.yaml"};

// The clip of the unguided group's typical run.
inline constexpr const char* kUnguidedVideo = "unguided";

}  // namespace gso::paper
