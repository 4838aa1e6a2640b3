#include "paper/figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/names.h"
#include "core/process.h"
#include "core/quote.h"
#include "paper/barrel_study.h"
#include "paper/figure_style.h"
#include "run/record.h"
#include "store/csv.h"
#include "store/metrics.h"
#include "store/records.h"
#include "store/run_dirs.h"
#include "store/stats.h"

namespace gso::paper {

namespace {

namespace fs = std::filesystem;

// The trace of one run as (minutes, value of column `name`); |value| when `absolute`.
void traceOf(const fs::path& run_dir, const std::string& name, bool absolute, std::vector<double>& t_min,
             std::vector<double>& v) {
  store::TraceRequest request;
  request.time_column = run::column::kTime;
  request.columns = {name};
  auto cols = store::readTrace((run_dir / store::kTraceFile).string(), request);
  t_min.clear();
  v.clear();
  const std::vector<double>& t = cols[run::column::kTime];
  for (size_t i = 0; i < t.size(); ++i) {
    t_min.push_back(t[i] / 60.0);
    v.push_back(absolute ? std::abs(cols[name][i]) : cols[name][i]);
  }
}

// `text` as a gnuplot single-quoted string (a ' inside is doubled), so no path or label ends the string; a
// control character (a newline would start a new gnuplot command) is refused.
std::string gnuplotString(const std::string& text) {
  if (hasControlCharacter(text)) {
    throw UserError(
        fmt::format("{} holds a control character, which a figure's path or label cannot carry", quoteValue(text)));
  }
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

// Cairo stamps a PDF with the time it was written (it ignores SOURCE_DATE_EPOCH), so the same data would give
// a different file each time. The date is set to the epoch in place: the same length, so the PDF's byte offsets
// stay valid.
void fixPdfCreationDate(const std::string& pdf) {
  std::fstream f(pdf, std::ios::in | std::ios::out | std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::string key = "/CreationDate (D:";
  const size_t at = text.find(key);
  if (at == std::string::npos) return;
  const size_t date = at + key.size();
  // D:YYYYMMDDHHmmSS, then Z (UTC) or the local time's offset +HH'mm' / -HH'mm'.
  const auto digits = [&](size_t from, size_t count) {
    if (from + count > text.size()) return false;
    for (size_t i = from; i < from + count; ++i) {
      if (!std::isdigit(static_cast<unsigned char>(text[i]))) return false;
    }
    return true;
  };
  if (!digits(date, 14) || date + 15 > text.size()) return;
  std::string epoch = "19700101000000";
  const char zone = text[date + 14];
  if (zone == '+' || zone == '-') {
    if (!digits(date + 15, 2) || date + 20 > text.size() || text[date + 17] != '\'' || !digits(date + 18, 2)) return;
    epoch += "+00'00";
  } else if (zone != 'Z') {
    return;
  }
  f.clear();
  f.seekp(static_cast<std::streamoff>(date));
  f.write(epoch.data(), static_cast<std::streamsize>(epoch.size()));
  if (!f) throw UserError(fmt::format("'{}': cannot fix its creation date", pdf));
}

}  // namespace

std::string dataBlock(const std::string& name, const std::vector<std::vector<double>>& columns) {
  std::string s = "$" + name + " << EOD\n";
  const size_t rows = columns.empty() ? 0 : columns[0].size();
  for (size_t r = 0; r < rows; ++r) {
    for (size_t c = 0; c < columns.size(); ++c) s += fmt::format(c ? " {}" : "{}", columns[c][r]);
    s += "\n";
  }
  return s + "EOD\n";
}

void plotFigure(const std::string& base, const std::string& data, const std::string& body, int width, int height) {
  const std::string png = base + ".png", svg = base + ".svg", pdf = base + ".pdf";
  gnuplotString(base);  // refuses a path gnuplot cannot be given, before anything is written
  // The same figure three times: PNG for the report, SVG for the web, PDF (vector, at 100 px per inch) for
  // LaTeX. Each starts from gnuplot's defaults and the shared style (figure_style.gp).
  const std::string figure = std::string("reset\n") + kFigureStyle + body + "unset multiplot\nset output\n";
  const std::string script = data +
                             fmt::format("set terminal pngcairo size {},{} font 'sans,11'\nset output {}\n", width,
                                         height, gnuplotString(png + ".partial")) +
                             figure +
                             fmt::format("set terminal svg size {},{} font 'sans,11' dynamic\nset output {}\n", width,
                                         height, gnuplotString(svg + ".partial")) +
                             figure +
                             fmt::format("set terminal pdfcairo size {}in,{}in font 'sans,8'\nset output {}\n",
                                         width / 100.0, height / 100.0, gnuplotString(pdf + ".partial")) +
                             figure;
  // gnuplot gets the script's name as one argument: no shell sees any path.
  if (findOnPath("gnuplot").empty()) {
    throw UserError(
        fmt::format("cannot draw '{}': gnuplot is not on PATH (Debian's gnuplot-nox; scripts/setup "
                    "installs it)",
                    base));
  }
  // In UTC (env, not a shell), so that the PDF's date has the same form in every time zone before it is fixed.
  // The script stands beside the figures only with them: under a temporary name until gnuplot has drawn them all.
  writeFileAtomically(base + ".gp.partial", script);
  const ProcessResult r = runProcess({"env", "TZ=UTC0", "gnuplot", base + ".gp.partial"});
  if (r.exit_status != 0) {
    for (const auto& f : {png, svg, pdf, base + ".gp"}) std::filesystem::remove(f + ".partial");
    std::string why = r.err;
    while (!why.empty() && why.back() == '\n') why.pop_back();
    throw UserError(
        fmt::format("gnuplot failed on '{}' (exit {}): {}", base, r.exit_status, why.empty() ? "no message" : why));
  }
  if (std::filesystem::exists(pdf + ".partial")) fixPdfCreationDate(pdf + ".partial");
  for (const auto& f : {png, svg, pdf, base + ".gp"}) {
    std::error_code ec;
    std::filesystem::rename(f + ".partial", f, ec);
    if (ec) throw UserError(fmt::format("gnuplot wrote no '{}.partial' ({})", f, ec.message()));
  }
}

void plotRunsFigure(const std::string& base, const RunsFigure& f) {
  GSO_CHECK(f.guided_mean.size() == f.guided_std.size() && f.guided_index.size() == f.guided_mean.size() &&
                f.unguided_mean.size() == f.unguided_std.size() && f.unguided_index.size() == f.unguided_mean.size(),
            "a runs figure's columns differ in length");
  // Each group at its runs' own numbers (1-based), so a group with a missing run keeps the others in place.
  const auto positions = [](const std::vector<long long>& index, double shift) {
    std::vector<double> x;
    for (const long long i : index) x.push_back(static_cast<double>(i) + 1 + shift);
    return x;
  };
  const std::vector<double> xg = positions(f.guided_index, -0.15), xu = positions(f.unguided_index, 0.15);
  long long last = 0;  // the highest run number of either group
  for (const auto* index : {&f.guided_index, &f.unguided_index}) {
    for (const long long i : *index) last = std::max(last, i + 1);
  }
  const size_t n = static_cast<size_t>(last);
  const store::SampleStats g = store::describe(f.guided_mean), u = store::describe(f.unguided_mean);
  const double all_x = static_cast<double>(n) + 2;
  std::string data = dataBlock("guided", {xg, f.guided_mean, f.guided_std}) +
                     dataBlock("unguided", {xu, f.unguided_mean, f.unguided_std}) +
                     dataBlock("allg", {{all_x - 0.15}, {g.mean}, {g.std}}) +
                     dataBlock("allu", {{all_x + 0.15}, {u.mean}, {u.std}});
  for (size_t k = 0; k < f.guided_t.size(); ++k) {
    data += dataBlock(fmt::format("tg{}", k), {f.guided_t[k], f.guided_v[k]});
    data += dataBlock(fmt::format("tu{}", k), {f.unguided_t[k], f.unguided_v[k]});
  }
  // The left panel's y range is fitted to the error bars (mean +- std) of every point, the "all" points too.
  double lo = std::min(g.mean - g.std, u.mean - u.std), hi = std::max(g.mean + g.std, u.mean + u.std);
  for (const auto& [mean, std] : {std::pair{&f.guided_mean, &f.guided_std}, {&f.unguided_mean, &f.unguided_std}}) {
    for (size_t i = 0; i < mean->size(); ++i) {
      lo = std::min(lo, (*mean)[i] - (*std)[i]);
      hi = std::max(hi, (*mean)[i] + (*std)[i]);
    }
  }
  const double pad = 0.04 * std::max(hi - lo, 1e-9);
  std::string body = "set multiplot title " + gnuplotString(f.title) + ".\"\\n\"\n";
  body += fmt::format(
      "set size 0.48,0.92\nset origin 0.0,0.0\nset xrange [0:{}]\nset yrange [{}:{}]\nset xlabel 'run'\n"
      "set ylabel {}\nset xtics 1,1,{} add ('all' {})\nunset mxtics\nset grid noxtics ytics\n"
      "plot $guided using 1:2:3 with yerrorbars lt 1 title 'with reward', "
      "$unguided using 1:2:3 with yerrorbars lt 2 title 'without reward', "
      "$allg using 1:2:3 with yerrorbars lt 1 ps 2 lw 2 notitle, "
      "$allu using 1:2:3 with yerrorbars lt 2 ps 2 lw 2 notitle\n",
      all_x + 1, lo - pad, hi + pad, gnuplotString(f.ylabel), n, all_x);
  // The traces of |v| or |omega_z| are non-negative: their axes start at 0.
  body +=
      "set xtics autofreq\nset mxtics\nset grid xtics ytics\nset xlabel 'time [min]'\nset autoscale x\n"
      "set yrange [0:*]\n";
  for (size_t k = 0; k < f.guided_t.size(); ++k) {
    body += fmt::format(
        "set size 0.52,0.46\nset origin 0.48,{}\nset ylabel {}\n"
        "plot $tg{} using 1:2 with lines lt 1 lw 1 title 'run {} with reward', "
        "$tu{} using 1:2 with lines lt 2 lw 1 title 'run {} without reward'\n",
        k == 0 ? 0.46 : 0.0, gnuplotString(f.trace_ylabel), k, f.trace_runs[k] + 1, k, f.trace_runs[k] + 1);
  }
  plotFigure(base, data, body, 1400, 600);
}

void plotGroupsFigure(const std::string& guided_dir, const std::string& unguided_dir, Metric metric,
                      const std::string& base) {
  const bool spin = metric == Metric::MeanAbsOmegaZ;
  const GroupRuns guided = collectGroup(guided_dir), unguided = collectGroup(unguided_dir);
  for (const auto& [dir, g] : {std::pair{&guided_dir, &guided}, {&unguided_dir, &unguided}}) {
    if (g->missing > 0) {
      std::fprintf(stderr, "gso: %s: %lld of %lld runs have no meta.json; the figure shows the %zu complete ones\n",
                   dir->c_str(), g->missing, g->runs, g->index.size());
    }
    if (g->index.empty()) throw UserError(*dir + ": no complete run to draw");
  }
  RunsFigure f;
  f.title = spin ? "Fig. 4: mean |ω_z| per run, with and without spin reward"
                 : "Fig. 3: mean speed |v| per run, with and without speed reward";
  f.ylabel = spin ? "|ω_z| [rad/s]" : "|v| [m/s]";
  f.trace_ylabel = f.ylabel;
  f.guided_mean = runMeans(guided, metric);
  f.guided_std = runStds(guided, metric);
  f.unguided_mean = runMeans(unguided, metric);
  f.unguided_std = runStds(unguided, metric);
  f.guided_index = guided.index;
  f.unguided_index = unguided.index;
  const char* trace_column = spin ? run::column::kOmega[2] : run::column::kSpeed;
  for (int k = 0; k < 2; ++k) {
    std::vector<double> t, v;
    traceOf(fs::path(guided_dir) / store::runDirName(k, guided.runs), trace_column, spin, t, v);
    f.guided_t.push_back(t);
    f.guided_v.push_back(v);
    traceOf(fs::path(unguided_dir) / store::runDirName(k, unguided.runs), trace_column, spin, t, v);
    f.unguided_t.push_back(t);
    f.unguided_v.push_back(v);
    f.trace_runs.push_back(k);
  }
  plotRunsFigure(base, f);
}

void plotBarrelFigure(const std::string& run_dir, const BarrelAnalysis& a, const std::string& base) {
  store::TraceRequest request;
  request.time_column = run::column::kTime;
  request.columns = {"x0", "h_0", "C_0_0", "C_0_1", "C_1_0", "C_1_1", run::column::kPhi};
  auto c = store::readTrace((fs::path(run_dir) / store::kTraceFile).string(), request);
  const std::vector<double>& t = c["t"];
  const size_t n = t.size();
  GSO_CHECK(a.roll_smooth.size() == n, "the Barrel's analysis is of another trace");
  const double w0 = a.window_start_s, w1 = a.window_end_s;
  std::vector<std::vector<double>> win(9);
  for (size_t i = 0; i < n; ++i) {
    if (t[i] < w0 || t[i] > w1) continue;
    for (auto [k, name] : {std::pair{0, "t"},
                           {1, "x0"},
                           {2, "h_0"},
                           {3, "C_0_0"},
                           {4, "C_0_1"},
                           {5, "C_1_0"},
                           {6, "C_1_1"},
                           {7, "phi"}}) {
      win[k].push_back(c[name][i]);
    }
    win[8].push_back(a.roll_smooth[i]);
  }
  std::string body = fmt::format(
      "set multiplot layout 1,2 title {}.\"\\n\" noenhanced\nset xlabel 'time [s]'\nset xrange [{}:{}]\n"
      "set ytics nomirror\nset y2tics\nset ylabel 'x_1, h_1'\nset y2label 'roll rate, 1-s mean [rad/s]'\n"
      "plot $w using 1:2 with lines lt 2 dt 1 lw 0.8 title 'x_1', $w using 1:3 with lines lt 1 lw 2 title 'h_1', "
      "$w using 1:9 axes x1y2 with lines lt 6 lw 1.5 title 'roll rate'\n"
      "set ylabel 'C_{{ij}}'\nset y2label 'φ [rad]'\n"
      "plot $w using 1:4 with lines lt 1 title 'C_{{11}}', $w using 1:5 with lines lt 3 title 'C_{{12}}', "
      "$w using 1:6 with lines lt 4 title 'C_{{21}}', $w using 1:7 with lines lt 5 title 'C_{{22}}', "
      "$w using 1:8 axes x1y2 with lines lt 7 title 'φ'\n",
      gnuplotString(fmt::format("Fig. 2: the Barrel, {:.0f}-{:.0f} s, a window {}", w0, w1, a.window_rule)), w0, w1);
  plotFigure(base, dataBlock("w", win), body, 1400, 560);
  // The whole run at about 10 rows per second is plenty for a 1400-pixel-wide plot.
  const size_t stride = std::max<size_t>(1, static_cast<size_t>(std::lround(0.1 / a.timing.rowInterval())));
  std::vector<double> tm, phi, rs;
  for (size_t i = 0; i < n; i += stride) {
    tm.push_back(t[i] / 60.0);
    phi.push_back(c["phi"][i]);
    rs.push_back(a.roll_smooth[i]);
  }
  plotFigure(base + "_phi", dataBlock("p", {tm, phi, rs}),
             "set title 'The Barrel: rotation angle φ of C (unwrapped) over the whole run'\n"
             "set xlabel 'time [min]'\nset ylabel 'φ [rad]'\nset y2label 'roll rate [rad/s]'\n"
             "set y2tics\nset ytics nomirror\nset key below\n"
             "plot $p using 1:2 with lines lt 7 title 'φ', "
             "$p using 1:3 axes x1y2 with lines lt 6 dt 1 lw 0.8 title 'roll rate (1-s mean)'\n",
             1400, 480);
}

void plotSweepFigure(const std::string& dir, const std::string& x_key, const std::string& metric,
                     const std::string& by_key, const std::string& base, const std::vector<std::string>& where) {
  const store::SweepRecord sweep = store::SweepRecord::read(dir);
  const store::GridAxis* x = nullptr;
  const store::GridAxis* by = nullptr;
  std::string keys;
  for (const store::GridAxis& a : sweep.grid) {
    keys += (keys.empty() ? "" : ", ") + a.key;
    if (a.key == x_key) x = &a;
    if (a.key == by_key) by = &a;
  }
  if (!x) throw UserError(fmt::format("--x '{}' is not a key of the sweep's grid ({})", x_key, keys));
  if (!by_key.empty() && !by)
    throw UserError(fmt::format("--by '{}' is not a key of the sweep's grid ({})", by_key, keys));
  if (by == x) throw UserError("--by must be another key than --x");
  std::map<std::string, std::string> fixed;
  for (const std::string& w : where) {
    const size_t eq = w.find('=');
    const std::string key = w.substr(0, eq), value = eq == std::string::npos ? "" : w.substr(eq + 1);
    const auto axis =
        std::find_if(sweep.grid.begin(), sweep.grid.end(), [&](const store::GridAxis& a) { return a.key == key; });
    if (eq == std::string::npos || axis == sweep.grid.end() ||
        std::find(axis->values.begin(), axis->values.end(), value) == axis->values.end()) {
      throw UserError(
          fmt::format("--where '{}': expected KEY=VALUE with a key and one of its values from the grid ({})", w, keys));
    }
    if (&*axis == x || &*axis == by) throw UserError(fmt::format("--where '{}': that key is --x or --by", w));
    fixed[key] = value;
  }
  for (const store::GridAxis& a : sweep.grid) {
    if (&a != x && &a != by && a.values.size() > 1 && !fixed.count(a.key)) {
      throw UserError(fmt::format("the grid also varies '{}' ({} values): choose it as --by or fix it with --where",
                                  a.key, a.values.size()));
    }
  }
  // The run metrics are in cells.csv; the Barrel's measures, once gso analyse barrel has run, in
  // barrel_cells.csv.
  const std::vector<store::Metric>& metrics = store::batchStatisticMetrics();
  const std::vector<store::Metric>& barrel = store::barrelMetrics();
  const std::optional<store::Metric> named = store::metricNamed(metric);
  const bool is_barrel = named && std::find(barrel.begin(), barrel.end(), *named) != barrel.end();
  if (!named || (!is_barrel && std::find(metrics.begin(), metrics.end(), *named) == metrics.end())) {
    throw UserError(fmt::format("--metric '{}': one of {} (or, after gso analyse barrel, {})", metric,
                                store::metricNames(metrics), store::metricNames(barrel)));
  }
  const std::vector<store::CellStatistic> rows =
      store::readCellsTable(dir, sweep.grid, is_barrel ? "barrel_cells.csv" : "cells.csv");
  // Numeric x values are placed at their values; words at 1, 2, ... with their names as tics.
  bool numeric = true;
  std::vector<double> xs;
  for (const std::string& v : x->values) {
    char* end = nullptr;
    const double d = std::strtod(v.c_str(), &end);
    numeric = numeric && end && *end == '\0' && std::isfinite(d);
    xs.push_back(d);
  }
  std::string tics;
  for (size_t i = 0; i < x->values.size(); ++i) {
    if (!numeric) xs[i] = static_cast<double>(i + 1);
    tics += fmt::format("{}{} {}", i ? ", " : "", gnuplotString(x->values[i]), xs[i]);
  }
  const std::vector<std::string> lines = by ? by->values : std::vector<std::string>{""};
  std::string data, plot;
  long long n_min = -1, n_max = 0;
  for (size_t l = 0; l < lines.size(); ++l) {
    std::vector<double> px, pm, ps;
    for (size_t i = 0; i < x->values.size(); ++i) {
      for (const store::CellStatistic& c : rows) {
        if (c.metric != metric || c.values.at(x->key) != x->values[i]) continue;
        if (std::any_of(fixed.begin(), fixed.end(), [&](const auto& f) { return c.values.at(f.first) != f.second; })) {
          continue;
        }
        if (by && c.values.at(by->key) != lines[l]) continue;
        if (std::isnan(c.mean)) continue;
        px.push_back(xs[i]);
        pm.push_back(c.mean);
        ps.push_back(std::isnan(c.std) ? 0.0 : c.std);
        n_min = n_min < 0 ? c.n : std::min(n_min, c.n);
        n_max = std::max(n_max, c.n);
      }
    }
    data += dataBlock(fmt::format("line{}", l), {px, pm, ps});
    const std::string title = by ? gnuplotString(by->key + " = " + lines[l]) + " noenhanced" : std::string("notitle");
    // The shared style's curve line types (not 6 and 7, the secondary and phi lines), solid, one per --by value.
    constexpr int kCurveTypes[] = {1, 2, 3, 4, 5, 8, 9};
    plot += fmt::format("{}$line{} using 1:2:3 with yerrorlines lt {} dt 1 lw 2 {}{}", l ? ", " : "", l,
                        kCurveTypes[l % std::size(kCurveTypes)], by ? "title " : "", title);
  }
  if (n_max == 0) throw UserError(fmt::format("'{}/cells.csv' has no complete cell for metric '{}'", dir, metric));
  const double lo = *std::min_element(xs.begin(), xs.end()), hi = *std::max_element(xs.begin(), xs.end());
  const double pad = hi > lo ? 0.08 * (hi - lo) : 0.5;
  // The metric's axis label from the metric table, in the paper's symbols (enhanced text).
  const std::string metric_label = gnuplotString(store::metricInfo(*named).label);
  const std::string seeds = n_min == n_max ? fmt::format("{}", n_max) : fmt::format("{}-{}", n_min, n_max);
  // The title names what is plotted; a second line, the cells held fixed. The key goes below the x label here,
  // as a plot title and a key both above the plot would push each other out of the frame.
  const std::string title =
      gnuplotString(fmt::format("{} vs {}, mean ± std over {} seeds per cell", metric, x->key, seeds)) +
      (fixed.empty() ? std::string() : ".\"\\n\"." + gnuplotString(fmt::format("{}", fmt::join(where, ", "))));
  std::string body = fmt::format(
      "set title {} noenhanced\nset xlabel {} noenhanced\nset ylabel {}\nset xrange [{}:{}]\n"
      "set xtics ({}) noenhanced\nunset mxtics\nset grid noxtics ytics\nset key below\nplot {}\n",
      title, gnuplotString(x->key), metric_label, lo - pad, hi + pad, tics, plot);
  ensureWritableDirectory(fs::path(base).parent_path().empty() ? "." : fs::path(base).parent_path().string());
  plotFigure(base, data, body, 1100, 560);
}

}  // namespace gso::paper
