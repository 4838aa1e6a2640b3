#include "experiment/reproduce.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/version.h"
#include "experiment/batch.h"
#include "experiment/csv.h"
#include "experiment/figures.h"
#include "experiment/run.h"
#include "experiment/run_dirs.h"
#include "experiment/stats.h"
#include "experiment/video.h"

namespace gso::experiment {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Group {
  std::string name;   // directory under out_dir
  std::string scene;  // file in scenes_dir
};

json readJson(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw UserError("cannot read '" + p.string() + "'");
  json j;
  in >> j;
  return j;
}

// Per-run summaries of a finished batch directory, in run order; failed runs are skipped (and listed).
struct RunData {
  std::vector<double> mean_speed, std_speed, mean_wz, std_wz;
  std::vector<int> index;
  long long runs = 0;  // of the batch, which names its run directories
  json failures = json::array();
};

RunData collect(const fs::path& batch_dir) {
  RunData d;
  const json summary = readJson(batch_dir / "summary.json");
  for (const auto& f : summary["failures"]) d.failures.push_back(f);
  d.runs = summary["runs"].get<long long>();
  for (long long i = 0; i < d.runs; ++i) {
    const fs::path meta = batch_dir / runDirName(i, d.runs) / "meta.json";
    if (!fs::exists(meta)) continue;
    const json m = readJson(meta);
    if (m.value("status", "") != "complete") continue;
    const json& s = m["summary"];
    d.mean_speed.push_back(s["mean_speed"].get<double>());
    d.std_speed.push_back(s["std_speed"].get<double>());
    d.mean_wz.push_back(s["mean_abs_omega_z"].get<double>());
    d.std_wz.push_back(s.value("std_abs_omega_z", 0.0));
    d.index.push_back(static_cast<int>(i));
  }
  return d;
}

json comparisonJson(const Comparison& c, const std::vector<double>& a, const std::vector<double>& b) {
  return {{"guided", {{"n", c.a.n}, {"mean", c.a.mean}, {"std", c.a.std}, {"runs", a}}},
          {"unguided", {{"n", c.b.n}, {"mean", c.b.mean}, {"std", c.b.std}, {"runs", b}}},
          {"ratio", c.ratio},
          {"welch_t", c.t},
          {"welch_df", c.df},
          {"p_value", c.p},
          {"hedges_g", c.hedges_g},
          {"hedges_g_ci95", {c.g_low, c.g_high}}};
}

// The trace of one run as (minutes, value) for a figure; value = |column| when `absolute`.
void traceOf(const fs::path& run_dir, const std::string& column, bool absolute, std::vector<double>& t_min,
             std::vector<double>& v) {
  auto cols = readColumns((run_dir / "trace.csv").string(), {"t", column}, {}, NonFinite::Reject);
  t_min.clear();
  v.clear();
  for (size_t i = 0; i < cols["t"].size(); ++i) {
    t_min.push_back(cols["t"][i] / 60.0);
    v.push_back(absolute ? std::abs(cols[column][i]) : cols[column][i]);
  }
}

size_t medianIndex(const std::vector<double>& v) {
  std::vector<size_t> order(v.size());
  for (size_t i = 0; i < v.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  return order[order.size() / 2];
}

// Fig. 2: the Barrel's run. Returns the measures of the acceptance list.
json barrelFigure(const fs::path& run_dir, const std::string& base) {
  auto c = readColumns((run_dir / "trace.csv").string(),
                       {"t", "x0", "h_0", "C_0_0", "C_0_1", "C_1_0", "C_1_1", "phi", "phi_u", "phi_residual",
                        "omega_x", "omega_y", "omega_z", "quat_w", "quat_x", "quat_y", "quat_z"},
                       {}, NonFinite::Accept);
  const auto& t = c["t"];
  const size_t n = t.size();
  // Roll rate about the barrel's own axis (body z in world): w . a.
  std::vector<double> roll(n), roll_smooth(n);
  for (size_t i = 0; i < n; ++i) {
    const double w = c["quat_w"][i], x = c["quat_x"][i], y = c["quat_y"][i], z = c["quat_z"][i];
    const double ax = 2 * (x * z + w * y), ay = 2 * (y * z - w * x), az = 1 - 2 * (x * x + y * y);
    roll[i] = c["omega_x"][i] * ax + c["omega_y"][i] * ay + c["omega_z"][i] * az;
  }
  // One-second running mean, to see the direction of rolling through the rocking.
  const size_t half = 25;
  for (size_t i = 0; i < n; ++i) {
    const size_t a = i >= half ? i - half : 0, b = std::min(n - 1, i + half);
    double s = 0;
    for (size_t k = a; k <= b; ++k) s += roll[k];
    roll_smooth[i] = s / static_cast<double>(b - a + 1);
  }
  // A reversal: the smoothed roll rate changes sign, having exceeded 1 rad/s in magnitude on both sides
  // within 30 s. The first one after 30 s picks the 60-s window of the figure.
  const double ten_min = 600.0;
  int reversals_10min = 0;
  double first_reversal = -1;
  double last_sign_time = -1e9;
  int last_sign = 0;
  for (size_t i = 0; i < n; ++i) {
    if (std::abs(roll_smooth[i]) < 1.0) continue;
    const int sign = roll_smooth[i] > 0 ? 1 : -1;
    if (last_sign != 0 && sign != last_sign && t[i] - last_sign_time < 30.0) {
      if (t[i] <= ten_min) ++reversals_10min;
      if (first_reversal < 0 && t[i] > 30.0) first_reversal = t[i];
    }
    last_sign = sign;
    last_sign_time = t[i];
  }
  // Without a reversal: the paper's 100-160 s, moved inside a shorter run.
  double w0 = first_reversal > 0 ? std::max(0.0, first_reversal - 30.0) : std::max(0.0, std::min(100.0, t[n - 1] - 60.0));
  double w1 = std::min(t[n - 1], w0 + 60.0);
  double phi_min = 1e300, phi_max = -1e300;
  std::vector<double> residual_10min;
  for (size_t i = 0; i < n && t[i] <= ten_min; ++i) {
    phi_min = std::min(phi_min, c["phi"][i]);
    phi_max = std::max(phi_max, c["phi"][i]);
    residual_10min.push_back(c["phi_residual"][i]);
  }
  std::vector<double> sorted = residual_10min;
  std::sort(sorted.begin(), sorted.end());
  const double residual_median = sorted.empty() ? 0.0 : sorted[sorted.size() / 2];

  std::vector<std::vector<double>> win(9);
  for (size_t i = 0; i < n; ++i) {
    if (t[i] < w0 || t[i] > w1) continue;
    for (auto [k, name] : {std::pair{0, "t"}, {1, "x0"}, {2, "h_0"}, {3, "C_0_0"}, {4, "C_0_1"}, {5, "C_1_0"},
                           {6, "C_1_1"}, {7, "phi"}}) {
      win[k].push_back(c[name][i]);
    }
    win[8].push_back(roll_smooth[i]);
  }
  std::string body = fmt::format(
      "set multiplot layout 1,2 title 'Fig. 2: the Barrel, {:.0f}-{:.0f} s'\nset xlabel 'time [s]'\n"
      "set key top left\nset ylabel 'x_1, h_1'\nset y2label 'roll rate [rad/s]'\nset y2tics\nset ytics nomirror\n"
      "plot $w using 1:2 with lines lc rgb '#2c3e50' title 'x_1', $w using 1:3 with lines lw 2 lc rgb '#c0392b' "
      "title 'h_1', $w using 1:9 axes x1y2 with lines dt 2 lc rgb '#7f8c8d' title 'roll rate (1-s mean)'\n"
      "set key below horizontal\nset ylabel 'C_{{ij}}'\nset y2label '{{/Symbol f}} [rad]'\n"
      "plot $w using 1:4 with lines title 'C_{{11}}', $w using 1:5 with lines title 'C_{{12}}', "
      "$w using 1:6 with lines title 'C_{{21}}', $w using 1:7 with lines title 'C_{{22}}', "
      "$w using 1:8 axes x1y2 with lines lw 2 lc rgb 'black' title '{{/Symbol f}}'\n",
      w0, w1);
  plotFigure(base,
             dataBlock("w", {win[0], win[1], win[2], win[3], win[4], win[5], win[6], win[7], win[8]}), body, 1400,
             560);
  std::vector<double> tm, phi, rs;
  for (size_t i = 0; i < n; i += 5) {
    tm.push_back(t[i] / 60.0);
    phi.push_back(c["phi"][i]);
    rs.push_back(roll_smooth[i]);
  }
  plotFigure(base + "_phi", dataBlock("p", {tm, phi, rs}),
             "set title 'The Barrel: rotation angle {/Symbol f} of C (unwrapped) over the whole run'\n"
             "set xlabel 'time [min]'\nset ylabel '{/Symbol f} [rad]'\nset y2label 'roll rate [rad/s]'\n"
             "set y2tics\nset ytics nomirror\nset key top left\n"
             "plot $p using 1:2 with lines lw 2 lc rgb 'black' title '{/Symbol f}', "
             "$p using 1:3 axes x1y2 with lines lc rgb '#7f8c8d' title 'roll rate (1-s mean)'\n",
             1400, 480);
  return {{"window_s", {w0, w1}},
          {"first_reversal_s", first_reversal},
          {"velocity_reversals_first_10min", reversals_10min},
          {"phi_range_first_10min_rad", phi_max - phi_min},
          {"phi_full_turn_first_10min", phi_max - phi_min >= 2 * M_PI},
          {"nonrotational_residual_median_first_10min", residual_median}};
}

std::string fmtNum(double v, int digits = 3) {
  if (!std::isfinite(v)) return "n/a";
  if (v != 0 && (std::abs(v) < 1e-3 || std::abs(v) >= 1e5)) return fmt::format("{:.{}e}", v, digits - 1);
  return fmt::format("{:.{}f}", v, digits);
}

std::string report(const json& s, bool html) {
  std::string md;
  const json& f3 = s["fig3"];
  const json& f4 = s["fig4"];
  const json& f2 = s["fig2"];
  md += "# Reproduction of Martius, Herrmann & Der (2007), Figs. 2-4\n\n";
  md += fmt::format("Scale: {} + {} Sphere runs of {} simulated minutes per figure (seeds {}..{}), a Barrel run "
                    "of {} minutes. gso {} ({}). Command: `{}`.\n\n",
                    s["scale"]["runs"].get<long long>(), s["scale"]["runs"].get<long long>(),
                    fmtNum(s["scale"]["duration_s"].get<double>() / 60.0, 0), 0,
                    s["scale"]["runs"].get<long long>() - 1, fmtNum(s["scale"]["barrel_duration_s"].get<double>() / 60.0, 0),
                    s["program"]["version"].get<std::string>(), s["program"]["git"].get<std::string>(),
                    s["command"].get<std::string>());
  auto table = [&](const json& f, const std::string& what, const std::string& unit, const std::string& claim,
                   const std::string& criterion) {
    md += "| | paper | gso |\n|---|---|---|\n";
    md += fmt::format("| claim | {} | criterion: {} |\n", claim, criterion);
    md += fmt::format("| guided: mean ± std of the run means of {} | — | {} ± {} {} (n = {}) |\n", what,
                      fmtNum(f["guided"]["mean"].get<double>()), fmtNum(f["guided"]["std"].get<double>()), unit,
                      f["guided"]["n"].get<long long>());
    md += fmt::format("| unguided | — | {} ± {} {} (n = {}) |\n", fmtNum(f["unguided"]["mean"].get<double>()),
                      fmtNum(f["unguided"]["std"].get<double>()), unit, f["unguided"]["n"].get<long long>());
    md += fmt::format("| ratio guided / unguided | {} | **{}** |\n", f["paper_ratio"].get<std::string>(),
                      fmtNum(f["ratio"].get<double>(), 2));
    md += fmt::format("| Welch's t-test | \"significantly larger\" | t = {}, df = {}, p = **{}** |\n",
                      fmtNum(f["welch_t"].get<double>(), 2), fmtNum(f["welch_df"].get<double>(), 1),
                      fmtNum(f["p_value"].get<double>(), 3));
    md += fmt::format("| effect size (Hedges' g, 95 % CI) | — | {} [{}, {}] |\n", fmtNum(f["hedges_g"].get<double>(), 2),
                      fmtNum(f["hedges_g_ci95"][0].get<double>(), 2), fmtNum(f["hedges_g_ci95"][1].get<double>(), 2));
    md += fmt::format("| meets the criterion | | **{}** |\n\n", f["pass"].get<bool>() ? "yes" : "no");
  };
  md += "## Fig. 3: speed reward\n\n![Fig. 3](figures/fig3.png) ([SVG](figures/fig3.svg))\n\n";
  table(f3, "|v|", "m/s", "guided runs about twice as fast", "ratio ≥ 1.8 and p < 0.01");
  md += "## Fig. 4: spin reward\n\n![Fig. 4](figures/fig4.png) ([SVG](figures/fig4.svg))\n\n";
  table(f4, "|ω_z|", "rad/s", "nearly all guided runs spin fast; unguided rarely", "ratio ≥ 3 and p < 0.01");
  md += "## Fig. 2: the Barrel's sweep\n\n![Fig. 2](figures/fig2.png) ([SVG](figures/fig2.svg))\n\n"
        "![phi over the run](figures/fig2_phi.png)\n\n";
  md += "| | paper | gso (first 10 minutes) |\n|---|---|---|\n";
  md += fmt::format("| φ runs through its whole range | yes, more or less periodically | range of unwrapped φ = {} rad "
                    "(full turn: **{}**) |\n",
                    fmtNum(f2["phi_range_first_10min_rad"].get<double>(), 2),
                    f2["phi_full_turn_first_10min"].get<bool>() ? "yes" : "no");
  md += fmt::format("| C is a scaled rotation | yes | median ‖non-rotational part‖ / ‖u R‖ = {} |\n",
                    fmtNum(f2["nonrotational_residual_median_first_10min"].get<double>(), 3));
  md += fmt::format("| velocity reverses | yes (100-160 s) | {} reversals; figure window {}-{} s |\n\n",
                    f2["velocity_reversals_first_10min"].get<int>(), fmtNum(f2["window_s"][0].get<double>(), 0),
                    fmtNum(f2["window_s"][1].get<double>(), 0));
  md += "## Failed runs\n\n";
  if (s["failures"].empty()) {
    md += "None.\n\n";
  } else {
    for (const auto& f : s["failures"]) md += "- " + f.dump() + "\n";
    md += "\n";
  }
  md += "## Videos of typical runs\n\n";
  if (s["videos"].empty()) md += "Not rendered (--no-video).\n\n";
  for (const auto& [name, v] : s["videos"].items()) {
    md += fmt::format("- [{}]({}): {}\n", name, v["file"].get<std::string>(), v["what"].get<std::string>());
  }
  md += "\n## Parameters\n\nEvery parameter of every run is in its `meta.json`; the scenes are `" +
        s["scenes"].dump() + "`. Numbers in this report are those of `summary.json`.\n";
  if (!html) return md;
  // A plain HTML rendering of the same text: headings, tables, images and links.
  std::string h = "<!DOCTYPE html><html><head><meta charset='utf-8'><title>gso reproduction</title><style>"
                  "body{font-family:sans-serif;max-width:1100px;margin:2em auto}table{border-collapse:collapse}"
                  "td,th{border:1px solid #ccc;padding:4px 8px}img{max-width:100%}</style></head><body>\n";
  std::istringstream in(md);
  std::string line;
  bool in_table = false;
  auto inline_md = [](std::string l) {
    std::string o;
    for (size_t i = 0; i < l.size(); ++i) {
      if (l.compare(i, 2, "![") == 0) {
        const size_t a = l.find("](", i), b = l.find(')', a);
        o += "<img alt='" + l.substr(i + 2, a - i - 2) + "' src='" + l.substr(a + 2, b - a - 2) + "'>";
        i = b;
      } else if (l[i] == '[' && l.find("](", i) != std::string::npos) {
        const size_t a = l.find("](", i), b = l.find(')', a);
        o += "<a href='" + l.substr(a + 2, b - a - 2) + "'>" + l.substr(i + 1, a - i - 1) + "</a>";
        i = b;
      } else if (l.compare(i, 2, "**") == 0) {
        const size_t b = l.find("**", i + 2);
        o += "<b>" + l.substr(i + 2, b - i - 2) + "</b>";
        i = b + 1;
      } else if (l[i] == '`') {
        const size_t b = l.find('`', i + 1);
        o += "<code>" + l.substr(i + 1, b - i - 1) + "</code>";
        i = b;
      } else {
        o += l[i];
      }
    }
    return o;
  };
  while (std::getline(in, line)) {
    if (line.rfind("|", 0) == 0) {
      if (line.rfind("|---", 0) == 0) continue;
      if (!in_table) h += "<table>\n";
      in_table = true;
      h += "<tr>";
      std::string cell;
      std::istringstream cells(line.substr(1));
      while (std::getline(cells, cell, '|')) h += "<td>" + inline_md(cell) + "</td>";
      h += "</tr>\n";
      continue;
    }
    if (in_table) h += "</table>\n";
    in_table = false;
    if (line.rfind("## ", 0) == 0) {
      h += "<h2>" + inline_md(line.substr(3)) + "</h2>\n";
    } else if (line.rfind("# ", 0) == 0) {
      h += "<h1>" + inline_md(line.substr(2)) + "</h1>\n";
    } else if (line.rfind("- ", 0) == 0) {
      h += "<li>" + inline_md(line.substr(2)) + "</li>\n";
    } else if (!line.empty()) {
      h += "<p>" + inline_md(line) + "</p>\n";
    }
  }
  if (in_table) h += "</table>\n";
  return h + "</body></html>\n";
}

// Figs. 3 and 4 from the batches in `out`: fig3_speed or fig4_spin beside unguided.
void runsFigure(const fs::path& out, const std::string& base, bool use_spin) {
  const RunData guided = collect(out / (use_spin ? "fig4_spin" : "fig3_speed")), unguided = collect(out / "unguided");
  RunsFigure f;
  f.title = use_spin ? "Fig. 4: mean |{/Symbol w}_z| per run, with and without spin reward"
                     : "Fig. 3: mean speed per run, with and without speed reward";
  f.ylabel = use_spin ? "|{/Symbol w}_z| [rad/s]" : "|v| [m/s]";
  f.trace_ylabel = f.ylabel;
  f.guided_mean = use_spin ? guided.mean_wz : guided.mean_speed;
  f.guided_std = use_spin ? guided.std_wz : guided.std_speed;
  f.unguided_mean = use_spin ? unguided.mean_wz : unguided.mean_speed;
  f.unguided_std = use_spin ? unguided.std_wz : unguided.std_speed;
  const fs::path gdir = out / (use_spin ? "fig4_spin" : "fig3_speed"), udir = out / "unguided";
  for (int k = 0; k < 2; ++k) {
    std::vector<double> t, v;
    traceOf(gdir / runDirName(k, guided.runs), use_spin ? "omega_z" : "speed", use_spin, t, v);
    f.guided_t.push_back(t);
    f.guided_v.push_back(v);
    traceOf(udir / runDirName(k, unguided.runs), use_spin ? "omega_z" : "speed", use_spin, t, v);
    f.unguided_t.push_back(t);
    f.unguided_v.push_back(v);
    f.trace_runs.push_back(k);
  }
  plotRunsFigure(base, f);
}

}  // namespace

void drawFigure(const std::string& name, const std::string& in_dir, const std::string& out_base) {
  if (name == "fig3" || name == "fig4") {
    runsFigure(in_dir, out_base, name == "fig4");
  } else if (name == "fig2") {
    barrelFigure(fs::path(in_dir) / "fig2_barrel" / runDirName(0, 1), out_base);
  } else {
    throw UserError("unknown figure '" + name + "' (fig2, fig3, fig4)");
  }
}

long long reproducePaper(const ReproduceOptions& o) {
  const long long runs = o.runs > 0 ? o.runs : (o.quick ? 4 : 20);
  const double duration = o.duration > 0 ? o.duration : (o.quick ? 600.0 : 3600.0);
  const double barrel_duration = o.barrel_duration > 0 ? o.barrel_duration : (o.quick ? 600.0 : 1200.0);
  if (runs < 2) throw UserError(fmt::format("reproduce needs at least 2 runs per group, got {}", runs));
  const fs::path out(o.out_dir), scenes(o.scenes_dir);
  ensureWritableDirectory(o.out_dir);
  const fs::path fig_dir = out / "figures";
  ensureWritableDirectory(fig_dir.string());
  fs::remove(out / "summary.json");
  const auto t0 = std::chrono::steady_clock::now();

  const std::vector<Group> groups{{"fig3_speed", "fig3_speed.yaml"},
                                  {"fig4_spin", "fig4_spin.yaml"},
                                  {"unguided", "sphere_unguided.yaml"}};
  long long failed = 0;
  for (const auto& g : groups) {
    BatchOptions b;
    b.scene_file = (scenes / g.scene).string();
    b.overrides = {fmt::format("duration={}", duration)};
    b.runs = runs;
    b.jobs = o.jobs;
    b.out_dir = (out / g.name).string();
    b.progress = true;
    std::fprintf(stderr, "reproduce: %s: %lld runs of %.0f s\n", g.name.c_str(), runs, duration);
    failed += runBatch(b).failed;
  }
  {
    BatchOptions b;
    b.scene_file = (scenes / "fig2_barrel.yaml").string();
    b.overrides = {fmt::format("duration={}", barrel_duration)};
    b.runs = 1;
    b.jobs = 1;
    b.out_dir = (out / "fig2_barrel").string();
    b.progress = true;
    std::fprintf(stderr, "reproduce: fig2_barrel: 1 run of %.0f s\n", barrel_duration);
    failed += runBatch(b).failed;
  }

  const RunData speed = collect(out / "fig3_speed"), spin = collect(out / "fig4_spin"),
                unguided = collect(out / "unguided");
  json s;
  s["format"] = "gso-reproduce-1";
  s["program"] = {{"version", kVersion}, {"git", kGitDescribe}};
  s["command"] = fmt::format("gso reproduce{} --out {}", o.quick ? " --quick" : "", o.out_dir) +
                 (o.runs > 0 ? fmt::format(" --runs {}", o.runs) : "") +
                 (o.duration > 0 ? fmt::format(" --duration {}", o.duration) : "");
  s["scale"] = {{"runs", runs}, {"duration_s", duration}, {"barrel_duration_s", barrel_duration}, {"quick", o.quick}};
  s["scenes"] = {"fig3_speed.yaml", "fig4_spin.yaml", "sphere_unguided.yaml", "fig2_barrel.yaml"};
  s["failures"] = json::array();
  for (const auto* d : {&speed, &spin, &unguided}) {
    for (const auto& f : d->failures) s["failures"].push_back(f);
  }

  const Comparison c3 = compare(speed.mean_speed, unguided.mean_speed);
  s["fig3"] = comparisonJson(c3, speed.mean_speed, unguided.mean_speed);
  s["fig3"]["metric"] = "mean speed |v| [m/s] per run";
  s["fig3"]["paper_ratio"] = "about 2";
  s["fig3"]["pass"] = c3.ratio >= 1.8 && c3.p < 0.01;
  const Comparison c4 = compare(spin.mean_wz, unguided.mean_wz);
  s["fig4"] = comparisonJson(c4, spin.mean_wz, unguided.mean_wz);
  s["fig4"]["metric"] = "mean |omega_z| [rad/s] per run";
  s["fig4"]["paper_ratio"] = "\"tremendous\"";
  s["fig4"]["pass"] = c4.ratio >= 3.0 && c4.p < 0.01;

  runsFigure(out, (fig_dir / "fig3").string(), false);
  runsFigure(out, (fig_dir / "fig4").string(), true);
  s["fig2"] = barrelFigure(out / "fig2_barrel" / runDirName(0, 1), (fig_dir / "fig2").string());

  s["videos"] = json::object();
  if (o.videos) {
    // A typical run is the one with the median run mean in its group; it is simulated again with a full
    // trace up to the middle of its duration, and 30 s around that point are filmed.
    const fs::path vid_dir = out / "videos";
    ensureWritableDirectory(vid_dir.string());
    struct Pick { std::string name, group, scene; const RunData* data; bool spin; };
    const std::vector<Pick> picks{{"speed_guided", "fig3_speed", "fig3_speed.yaml", &speed, false},
                                  {"unguided", "unguided", "sphere_unguided.yaml", &unguided, false},
                                  {"spin_guided", "fig4_spin", "fig4_spin.yaml", &spin, true}};
    for (const auto& p : picks) {
      const auto& metric = p.spin ? p.data->mean_wz : p.data->mean_speed;
      if (metric.empty()) continue;
      const int run = p.data->index[medianIndex(metric)];
      const double t_mid = std::floor(duration / 2);
      const fs::path run_dir = vid_dir / (p.name + "-" + runDirName(run, runs));
      Scene scene;
      loadScene(scene, (scenes / p.scene).string(),
                {fmt::format("seed={}", run), fmt::format("duration={}", t_mid + 15), "output.trace_every=1"});
      RunOptions ro;
      ro.out_dir = run_dir.string();
      // Kept from an earlier reproduce only if it ran with exactly these parameters.
      const bool current = fs::exists(run_dir / "meta.json") &&
                           readJson(run_dir / "meta.json")["params"] == scene.table.toJson();
      if (!current) runScene(scene, ro);
      VideoOptions vo;
      vo.out_file = (vid_dir / (p.name + ".mp4")).string();
      vo.overrides = {fmt::format("video.start={}", std::max(0.0, t_mid - 15)), fmt::format("video.end={}", t_mid + 15),
                      "video.width=960", "video.height=540"};
      vo.progress = true;
      if (!current || !fs::exists(vo.out_file)) renderRunVideo(run_dir.string(), vo);
      s["videos"][p.name] = {{"file", fs::relative(vo.out_file, out).string()},
                             {"what", fmt::format("{} run {} (median {} of its group), {:.0f}-{:.0f} s", p.group, run,
                                                  p.spin ? "mean |w_z|" : "mean speed", t_mid - 15, t_mid + 15)}};
    }
  }
  s["timing"] = {{"wall_time_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()}};
  writeFileAtomically((out / "report.md").string(), report(s, false));
  writeFileAtomically((out / "report.html").string(), report(s, true));
  writeFileAtomically((out / "summary.json").string(), s.dump(2) + "\n");
  return failed;
}

}  // namespace gso::experiment
