#include "experiment/figures.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "experiment/stats.h"

namespace gso::experiment {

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
  const std::string png = base + ".png", svg = base + ".svg";
  const std::string script = data +
                             fmt::format("set terminal pngcairo size {},{} font 'sans,11' enhanced\n"
                                         "set output '{}.partial'\n",
                                         width, height, png) +
                             body + "unset multiplot\nset output\n" +
                             fmt::format("set terminal svg size {},{} font 'sans,11' enhanced dynamic\n"
                                         "set output '{}.partial'\n",
                                         width, height, svg) +
                             body + "unset multiplot\nset output\n";
  writeFileAtomically(base + ".gp", script);
  const std::string cmd = "gnuplot '" + base + ".gp' 2>'" + base + ".gnuplot.log'";
  const int status = std::system(cmd.c_str());
  if (status != 0) {
    throw UserError(fmt::format("gnuplot failed on '{}.gp' (status {}; see {}.gnuplot.log; scripts/setup installs "
                                "gnuplot-nox)",
                                base, status, base));
  }
  for (const auto& f : {png, svg}) std::filesystem::rename(f + ".partial", f);
  std::filesystem::remove(base + ".gnuplot.log");
}

void plotRunsFigure(const std::string& base, const RunsFigure& f) {
  const size_t n = f.guided_mean.size();
  std::vector<double> xg, xu;
  for (size_t i = 0; i < n; ++i) {
    xg.push_back(static_cast<double>(i) + 1 - 0.15);
    xu.push_back(static_cast<double>(i) + 1 + 0.15);
  }
  const SampleStats g = describe(f.guided_mean), u = describe(f.unguided_mean);
  const double all_x = static_cast<double>(n) + 2;
  std::string data = dataBlock("guided", {xg, f.guided_mean, f.guided_std}) +
                     dataBlock("unguided", {xu, f.unguided_mean, f.unguided_std}) +
                     dataBlock("allg", {{all_x - 0.15}, {g.mean}, {g.std}}) +
                     dataBlock("allu", {{all_x + 0.15}, {u.mean}, {u.std}});
  for (size_t k = 0; k < f.guided_t.size(); ++k) {
    data += dataBlock(fmt::format("tg{}", k), {f.guided_t[k], f.guided_v[k]});
    data += dataBlock(fmt::format("tu{}", k), {f.unguided_t[k], f.unguided_v[k]});
  }
  std::string body = "set multiplot title '" + f.title + "'\n";
  body += fmt::format(
      "set size 0.48,0.92\nset origin 0.0,0.0\nset xrange [0:{}]\nset xlabel 'run'\nset ylabel '{}'\n"
      "set xtics 1,1,{} add ('all' {})\nset key top left\nset grid ytics lc rgb '#dddddd'\n"
      "plot $guided using 1:2:3 with yerrorbars pt 13 ps 1.3 lc rgb '#c0392b' title 'with reward', "
      "$unguided using 1:2:3 with yerrorbars pt 3 ps 1.3 lc rgb '#2c3e50' title 'without reward', "
      "$allg using 1:2:3 with yerrorbars pt 13 ps 2 lw 2 lc rgb '#c0392b' notitle, "
      "$allu using 1:2:3 with yerrorbars pt 3 ps 2 lw 2 lc rgb '#2c3e50' notitle\n",
      all_x + 1, f.ylabel, n, all_x);
  body += "set xtics autofreq\nunset grid\nset xlabel 'time [min]'\nset autoscale x\n";
  for (size_t k = 0; k < f.guided_t.size(); ++k) {
    body += fmt::format(
        "set size 0.52,0.46\nset origin 0.48,{}\nset ylabel '{}'\nset key top right\n"
        "plot $tg{} using 1:2 with lines lw 1 lc rgb '#c0392b' title 'run {} with reward', "
        "$tu{} using 1:2 with lines lw 1 dt 2 lc rgb '#2c3e50' title 'run {} without reward'\n",
        k == 0 ? 0.46 : 0.0, f.trace_ylabel, k, f.trace_runs[k] + 1, k, f.trace_runs[k] + 1);
  }
  plotFigure(base, data, body, 1400, 600);
}

}  // namespace gso::experiment
