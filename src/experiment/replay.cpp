#include "experiment/replay.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/version.h"
#include "experiment/loop.h"
#include "experiment/record.h"

namespace gso::experiment {

namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

int findColumn(const std::vector<std::string>& header, const std::string& name) {
  for (size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

ReplayResult replaySensors(const Scene& scene, const std::string& file, const std::string& out_dir) {
  const SceneParams& p = scene.params;
  std::ifstream in(file);
  if (!in) throw UserError("cannot read sensor file '" + file + "': " + std::strerror(errno));
  std::string line;
  if (!std::getline(in, line)) throw UserError(file + ": empty file, expected a header row");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> header = splitCsv(line);

  ReplayResult result;
  result.input_columns = findColumn(header, "xn0") >= 0 ? "xn" : "x";
  std::vector<int> xcol;
  for (int i = 0;; ++i) {
    const int c = findColumn(header, result.input_columns + std::to_string(i));
    if (c < 0) break;
    xcol.push_back(c);
  }
  if (xcol.empty()) throw UserError(file + ":1: no sensor columns: expected x0, x1, ... (or xn0, xn1, ...)");
  const int n = static_cast<int>(xcol.size());
  const int m = n;
  const int tcol = findColumn(header, "t");
  int rcol = findColumn(header, "r");
  if (rcol < 0) rcol = findColumn(header, "reward");
  result.sensors = n;

  Streams streams(p.seed);
  auto controller = makeController(p, n, m, streams.controller);
  const RecordSchema schema = RecordSchema::replay(n, m, controller->internalColumns());
  ensureWritableDirectory(out_dir);
  const std::filesystem::path dir(out_dir);
  std::filesystem::remove(dir / "meta.json");
  CsvSink trace((dir / "trace.csv").string(), schema);

  const double control_dt = p.physics.dt * static_cast<double>(p.physics.control_interval);
  std::vector<double> x(n), y(m), internals(controller->internalNames().size()), row(schema.size());
  long long line_no = 1;
  auto number = [&](const std::vector<std::string>& cells, int col) {
    if (col >= static_cast<int>(cells.size())) {
      throw UserError(fmt::format("{}:{}: missing column '{}' ({} cells, header has {})", file, line_no,
                                  header[col], cells.size(), header.size()));
    }
    const std::string& text = cells[col];
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || *end != '\0' || !std::isfinite(v)) {
      throw UserError(fmt::format("{}:{}: column '{}' value '{}' is not a finite number", file, line_no,
                                  header[col], text));
    }
    return v;
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> cells = splitCsv(line);
    for (int i = 0; i < n; ++i) x[i] = number(cells, xcol[i]);
    const double t = tcol >= 0 ? number(cells, tcol) : static_cast<double>(result.steps) * control_dt;
    const double r = rcol >= 0 ? number(cells, rcol) : 0.0;
    controller->step(t, x.data(), r, y.data());
    if (!internals.empty()) controller->internals(internals.data());
    StepRecord record;
    record.t = t;
    record.xn = x.data();
    record.y = y.data();
    record.reward = r;
    record.internals = internals.data();
    schema.flatten(record, row.data());
    trace.write(row.data());
    ++result.steps;
  }
  if (result.steps == 0) throw UserError(file + ": no data rows after the header");
  trace.commit();

  nlohmann::json j;
  j["format"] = "gso-replay-1";
  j["status"] = "complete";
  j["input"] = {{"file", file}, {"columns", result.input_columns}, {"sensors", n}, {"rows", result.steps}};
  j["scene"] = {{"name", p.name}, {"file", scene.file}};
  j["seed"] = p.seed;
  j["params"] = scene.table.toJson();
  j["program"] = {{"name", "gso"}, {"version", kVersion}, {"git", kGitDescribe}};
  writeFileAtomically((dir / "meta.json").string(), j.dump(2) + "\n");
  return result;
}

}  // namespace gso::experiment
