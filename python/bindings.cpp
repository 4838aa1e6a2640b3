// The gso Python module's native part (_gso): the project's own readers, runners and checks, called from Python.
// Every record is read by the store's readers (store/records.h), so a damaged file raises the message the command
// line prints; runs, batches and sweeps go through the same functions as `gso run`, `gso batch` and `gso sweep`,
// with the GIL released while they simulate. The Python package (python/gso/__init__.py) builds the pandas
// DataFrames from what this returns.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <dlfcn.h>

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "campaign/batch.h"
#include "campaign/sweep.h"
#include "control/noise.h"
#include "core/error.h"
#include "core/quote.h"
#include "core/rng.h"
#include "core/version.h"
#include "physics/robot.h"
#include "physics/robot_definition.h"
#include "render/frame_renderer.h"
#include "render/video_module.h"
#include "render/video_writer.h"
#include "run/run.h"
#include "run/scenes.h"
#include "run/video.h"
#include "store/csv.h"
#include "store/metrics.h"
#include "store/records.h"
#include "store/run_dirs.h"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

// A run that diverged: raised as gso.DivergedError with the run's message and where its error.json is.
struct Diverged : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// This module's own directory (the built package's build/python/gso, or the installed site's gso/), from which it
// finds the video module and the shipped scenes; empty when the loader cannot say.
const fs::path& packageDir() {
  static const fs::path dir = [] {
    Dl_info info{};
    if (::dladdr(reinterpret_cast<void*>(&packageDir), &info) == 0 || info.dli_fname == nullptr) return fs::path();
    std::error_code ec;
    return fs::absolute(info.dli_fname, ec).parent_path();
  }();
  return dir;
}

// Where gso-video.so may be, in order: beside the gso of the build tree this module was built in, else where the
// install put it.
const std::vector<std::string>& videoModulePlaces() {
  static const std::vector<std::string> places = [] {
    std::vector<std::string> p;
    if (packageDir().empty()) return p;
    for (const char* rel : {GSO_VIDEO_MODULE_FROM_BUILT_PACKAGE, GSO_VIDEO_MODULE_FROM_INSTALLED_PACKAGE}) {
      p.push_back((packageDir() / rel).lexically_normal().string());
    }
    return p;
  }();
  return places;
}

// The shipped scenes, for bare scene names as the command line takes them: where the install put them relative to
// this module's file, else the source tree that a file beside the built module names.
const gso::run::ShippedScenes& shippedScenes() {
  static const gso::run::ShippedScenes scenes = [] {
    std::vector<std::string> places;
    if (!packageDir().empty()) {
      places.push_back((packageDir() / GSO_SCENES_FROM_INSTALLED_PACKAGE).lexically_normal().string());
      std::ifstream recorded(packageDir() / "gso-source-tree");
      std::string line;
      if (std::getline(recorded, line) && !line.empty()) places.push_back((fs::path(line) / "scenes").string());
    }
    return gso::run::ShippedScenes(places);
  }();
  return scenes;
}

// ---- Python values as the command line's values
//
// Every value the Python surface takes reaches the scene as `--set`, `--seed`, `--duration` and the campaign flags
// would give it, and is refused where they refuse it. A value is converted by its Python type, never through str(),
// which would run "<object object at 0x...>" as a name, let a list's strings and commas become more entries, and
// give the C++ side a text that a NUL cuts short. Every refusal is a gso.Error naming the argument or key: the
// module's functions take py::object and convert it here, so that neither a pybind TypeError nor a truncation by
// int() reaches the user.

std::string typeName(py::handle v) { return Py_TYPE(v.ptr())->tp_name; }

// A str as UTF-8; nullopt when it holds a lone surrogate, which no UTF-8 text can hold.
std::optional<std::string> utf8(py::handle s) {
  Py_ssize_t size = 0;
  const char* data = PyUnicode_AsUTF8AndSize(s.ptr(), &size);
  if (data == nullptr) {
    PyErr_Clear();
    return std::nullopt;
  }
  return std::string(data, static_cast<size_t>(size));
}

// How a Python value is quoted back in a message: a str as its text, anything else as its repr, through
// quoteValue, which escapes a NUL and shortens a long value.
std::string shown(py::handle v) {
  if (PyUnicode_Check(v.ptr())) {
    if (const auto s = utf8(v)) return gso::quoteValue(*s);
    // A lone surrogate, written as Python escapes it ('\ud800').
    PyObject* escaped = PyUnicode_AsEncodedString(v.ptr(), "utf-8", "backslashreplace");
    if (escaped == nullptr) throw py::error_already_set();
    return gso::quoteValue(py::reinterpret_steal<py::bytes>(escaped).cast<std::string>());
  }
  try {
    return gso::quoteValue(py::repr(v).cast<std::string>());
  } catch (const py::error_already_set&) {  // an int of more digits than Python writes, a repr that raises
  } catch (const py::cast_error&) {
  }
  if (PyLong_Check(v.ptr())) return fmt::format("an integer of {} bits", v.attr("bit_length")().cast<long long>());
  return "a value of type " + typeName(v);
}

bool isNumpy(py::handle v, const char* type) { return py::isinstance(v, py::module_::import("numpy").attr(type)); }

// An int or a numpy integer; a bool is not one (Python's bool is an int, but True is no count of runs).
bool isInteger(py::handle v) { return (PyLong_Check(v.ptr()) && !PyBool_Check(v.ptr())) || isNumpy(v, "integer"); }

// The exact value of an integer (isInteger) as a Python int.
py::int_ exactInt(py::handle v) {
  PyObject* i = PyNumber_Index(v.ptr());
  if (i == nullptr) throw py::error_already_set();
  return py::reinterpret_steal<py::int_>(i);
}

// An integer argument that is no parameter (runs, seed0, jobs, an index), refused as the command line refuses
// `--runs 2.7`: a float is refused even when whole, so that no value is truncated.
long long integerArgument(py::handle v, const std::string& name, long long lo, long long hi) {
  const std::string refused = fmt::format(" is not an integer from {} to {}", lo, hi);
  if (!isInteger(v)) throw gso::UserError(name + " " + shown(v) + " (" + typeName(v) + ")" + refused);
  const py::int_ i = exactInt(v);
  int overflow = 0;
  const long long x = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
  if (overflow != 0 || x < lo || x > hi) throw gso::UserError(name + " " + shown(i) + refused);
  return x;
}

// A generator's seed: any 64-bit unsigned integer.
std::uint64_t rngSeed(py::handle v) {
  const std::string refused = fmt::format(" is not an integer from 0 to {}", std::numeric_limits<std::uint64_t>::max());
  if (!isInteger(v)) throw gso::UserError("seed " + shown(v) + " (" + typeName(v) + ")" + refused);
  const py::int_ i = exactInt(v);
  const unsigned long long x = PyLong_AsUnsignedLongLong(i.ptr());
  if (x == static_cast<unsigned long long>(-1) && PyErr_Occurred()) {
    PyErr_Clear();
    throw gso::UserError("seed " + shown(i) + refused);
  }
  return x;
}

double realArgument(py::handle v, const std::string& name) {
  const bool number = (PyFloat_Check(v.ptr()) || isInteger(v) || isNumpy(v, "floating")) && !PyBool_Check(v.ptr());
  if (!number) throw gso::UserError(name + " " + shown(v) + " (" + typeName(v) + ") is not a number");
  const double x = PyFloat_AsDouble(v.ptr());
  if (x == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();
    throw gso::UserError(name + " " + shown(v) + " is out of range for a double");
  }
  return x;
}

// An integer as a parameter value: a JSON integer when it has 64 bits, else its exact decimal text, which the
// scene reader reads as it reads any number given as text (and refuses as out of range where a number of that
// size is).
nlohmann::json integerJson(const py::int_& i, const std::string& who) {
  int overflow = 0;
  const long long x = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
  if (overflow == 0) return x;
  if (overflow > 0) {
    const unsigned long long u = PyLong_AsUnsignedLongLong(i.ptr());
    if (!(u == static_cast<unsigned long long>(-1) && PyErr_Occurred())) return u;
    PyErr_Clear();
  }
  try {
    return py::str(static_cast<py::handle>(i)).cast<std::string>();
  } catch (const py::error_already_set&) {  // more digits than Python writes (sys.get_int_max_str_digits)
    throw gso::UserError(
        fmt::format("{} = an integer of {} bits is out of range", who, i.attr("bit_length")().cast<long long>()));
  }
}

constexpr const char* kScalarTypes = "a bool, an int, a float or a str";
constexpr const char* kValueTypes = "a bool, an int, a float, a str or a list of them";

// One Python value as the parameter value it stands for: a bool or numpy bool a boolean, an int or numpy integer
// an integer, a float or numpy floating a double (finite, as the scene reader wants it), a str a string without
// NUL, a list, tuple or 1-D numpy array a list of those. `who` names it in messages ("set: key 'physics.dt'").
nlohmann::json parameterValue(py::handle v, const std::string& who, bool in_list = false) {
  PyObject* p = v.ptr();
  if (PyBool_Check(p) || isNumpy(v, "bool_")) return PyObject_IsTrue(p) == 1;
  if (isInteger(v)) return integerJson(exactInt(v), who);
  if (PyFloat_Check(p) || isNumpy(v, "floating")) {
    const double x = PyFloat_AsDouble(p);
    if (x == -1.0 && PyErr_Occurred()) throw py::error_already_set();
    if (!std::isfinite(x)) {
      throw gso::UserError(who + " expects a finite number, got " + (std::isnan(x) ? "nan" : x > 0 ? "inf" : "-inf"));
    }
    return x;
  }
  if (PyUnicode_Check(p)) {
    const std::optional<std::string> s = utf8(v);
    if (!s) throw gso::UserError(who + " = " + shown(v) + " is not UTF-8 text (it holds a lone surrogate)");
    if (s->find('\0') != std::string::npos) throw gso::UserError(who + " = " + gso::quoteValue(*s) + " holds a NUL");
    return *s;
  }
  if (!in_list && (PyList_Check(p) || PyTuple_Check(p))) {
    nlohmann::json list = nlohmann::json::array();
    const py::sequence entries = py::reinterpret_borrow<py::sequence>(v);
    for (size_t i = 0; i < entries.size(); ++i) {
      list.push_back(parameterValue(entries[i], who + " entry " + std::to_string(i + 1), true));
    }
    return list;
  }
  if (!in_list && py::isinstance<py::array>(v)) {
    const auto a = py::reinterpret_borrow<py::array>(v);
    if (a.ndim() == 1) return parameterValue(a.attr("tolist")(), who);
    throw gso::UserError(who + " expects " + kValueTypes + ", got a numpy array of shape " +
                         py::repr(a.attr("shape")).cast<std::string>());
  }
  throw gso::UserError(who + " expects " + (in_list ? kScalarTypes : kValueTypes) + ", got " + typeName(v));
}

bool isMapping(py::handle v) { return py::isinstance(v, py::module_::import("collections.abc").attr("Mapping")); }

// A key of set= or grid=: a str, without NUL, and without '=', which --set takes as the end of the key.
std::string mappingKey(py::handle k, const std::string& arg) {
  if (!PyUnicode_Check(k.ptr()))
    throw gso::UserError(arg + ": key " + shown(k) + " (" + typeName(k) + ") is not a str");
  const std::optional<std::string> key = utf8(k);
  if (!key) throw gso::UserError(arg + ": key " + shown(k) + " is not UTF-8 text (it holds a lone surrogate)");
  if (key->find('\0') != std::string::npos)
    throw gso::UserError(arg + ": key " + gso::quoteValue(*key) + " holds a NUL");
  if (key->find('=') != std::string::npos) {
    throw gso::UserError(arg + ": key " + gso::quoteValue(*key) + " holds '=', which ends a key in key=value");
  }
  return *key;
}

std::vector<std::pair<py::object, py::object>> mappingItems(py::handle m) {
  std::vector<std::pair<py::object, py::object>> items;
  for (const py::handle item : m.attr("items")()) {
    const auto kv = py::reinterpret_borrow<py::sequence>(item);
    items.emplace_back(kv[0], kv[1]);
  }
  return items;
}

// set= as the --set texts that give its values, in its order.
std::vector<std::string> overridesOf(py::handle set, const gso::ParamTable& table) {
  std::vector<std::string> out;
  if (set.is_none()) return out;
  if (!isMapping(set)) {
    throw gso::UserError("set: expects a mapping of keys to values ({'physics.dt': 0.005}), got " + typeName(set));
  }
  for (const auto& [k, v] : mappingItems(set)) {
    const std::string key = mappingKey(k, "set");
    out.push_back(key + "=" + table.valueText(key, parameterValue(v, "set: key " + gso::quoteValue(key)), "--set"));
  }
  return out;
}

// grid= as the sweep's axes: each value converted as a set= value is, then as the text --grid would give: a string
// as it is, so that the sweep's rule for grid values (a plain number or word) refuses 'a,b' as it does on the
// command line; never joined with commas.
std::vector<gso::campaign::GridAxis> gridOf(py::handle grid, const gso::ParamTable& table) {
  if (!isMapping(grid)) {
    throw gso::UserError("grid: expects a mapping of keys to lists of values ({'reward.scale': [1.5, 3]}), got " +
                         typeName(grid));
  }
  std::vector<gso::campaign::GridAxis> axes;
  for (const auto& [k, values] : mappingItems(grid)) {
    gso::campaign::GridAxis axis;
    axis.key = mappingKey(k, "grid");
    const std::string who = "grid: key " + gso::quoteValue(axis.key);
    const bool list = PyList_Check(values.ptr()) || PyTuple_Check(values.ptr()) ||
                      (py::isinstance<py::array>(values) && py::reinterpret_borrow<py::array>(values).ndim() == 1);
    if (!list) throw gso::UserError(who + " expects a list of values, got " + typeName(values));
    const py::sequence entries =
        py::reinterpret_borrow<py::sequence>(py::isinstance<py::array>(values) ? values.attr("tolist")() : values);
    if (entries.size() == 0) throw gso::UserError(who + " has no values");
    for (const py::handle e : entries) {
      const nlohmann::json j = parameterValue(e, who, true);
      axis.values.push_back(j.is_string() ? j.get<std::string>() : table.valueText(axis.key, j, "--grid"));
    }
    axes.push_back(std::move(axis));
  }
  return axes;
}

// seed= as --seed's text: an int or numpy integer, whose range the scene reader checks as it checks --seed's.
std::optional<std::string> seedText(py::handle seed, const gso::ParamTable& table) {
  if (seed.is_none()) return std::nullopt;
  if (!isInteger(seed)) {
    throw gso::UserError("seed " + shown(seed) + " (" + typeName(seed) +
                         ") is not an integer (an int or a numpy integer)");
  }
  return table.valueText("seed", integerJson(exactInt(seed), "seed"), "--seed");
}

// duration= as --duration's text: "90s", 90 or 1.5 (seconds), as the scene reader reads a duration.
std::optional<std::string> durationText(py::handle duration, const gso::ParamTable& table) {
  if (duration.is_none()) return std::nullopt;
  return table.valueText("duration", parameterValue(duration, "duration"), "--duration");
}

// A path argument (str, bytes or os.PathLike) as the file name's bytes, refused when it holds a NUL, which would
// cut it short where it reaches the system.
std::string pathArgument(py::handle v, const std::string& name) {
  py::object encoded;
  try {
    encoded = py::module_::import("os").attr("fsencode")(v);
  } catch (const py::error_already_set& e) {
    if (e.matches(PyExc_TypeError)) {
      throw gso::UserError(name + ": expects a path (str, bytes or os.PathLike), got " + typeName(v));
    }
    if (e.matches(PyExc_UnicodeError)) {
      throw gso::UserError(name + " " + shown(v) + " is not a file name this system can encode");
    }
    throw;
  }
  const std::string path = encoded.cast<std::string>();
  if (path.find('\0') != std::string::npos) throw gso::UserError(name + " " + gso::quoteValue(path) + " holds a NUL");
  return path;
}

// out=: a path, or None for the command line's default (outputs/NAME).
std::string outArgument(py::handle out) { return out.is_none() ? "" : pathArgument(out, "out"); }

// The CLI's bounds of --jobs (src/app/main.cpp) and --seed0.
constexpr long long kMaxJobs = 1000000;
constexpr long long kMaxSeed = std::numeric_limits<long long>::max();

// The arguments of gso.run and gso.Simulation, converted before anything is opened or written.
struct RunArguments {
  std::string scene;
  std::vector<std::string> sets;
  std::optional<std::string> seed, duration;
  std::string out;
};

RunArguments runArguments(py::handle scene, py::handle set, py::handle seed, py::handle duration, py::handle out) {
  const auto registry = gso::run::newScene();  // the keys and their kinds, for the values' texts
  RunArguments a;
  a.scene = shippedScenes().resolve(pathArgument(scene, "scene"));
  a.sets = overridesOf(set, registry->table);
  a.seed = seedText(seed, registry->table);
  a.duration = durationText(duration, registry->table);
  a.out = outArgument(out);
  return a;
}

// The scene a complete run's record gives, as `gso render` rebuilds it.
std::unique_ptr<gso::Scene> sceneOfRun(const gso::store::RunRecord& record, const fs::path& run_dir) {
  auto scene = gso::run::newScene();
  scene->table.loadYamlString(record.params.dump(), (run_dir / gso::store::RunRecord::kCompleteFile).string());
  return scene;
}

// A CSV table as its header and its cells, each a string (the caller types the columns); read by the one CSV
// reader, so a damaged table raises what the command line says.
py::tuple readTable(const std::string& file) {
  gso::store::CsvReader csv(file);
  std::vector<std::vector<std::string>> rows;
  while (csv.next()) {
    std::vector<std::string> row;
    for (size_t c = 0; c < csv.header().size(); ++c) row.emplace_back(csv.cell(static_cast<int>(c)));
    rows.push_back(std::move(row));
  }
  return py::make_tuple(csv.header(), rows);
}

// trace.csv as its column names and a rows x columns array of doubles (inf and nan kept: phi_residual holds inf
// while C is zero).
py::tuple readTraceArray(const std::string& file) {
  gso::store::CsvReader csv(file);
  const size_t columns = csv.header().size();
  std::vector<double> values;
  size_t rows = 0;
  while (csv.next()) {
    for (size_t c = 0; c < columns; ++c)
      values.push_back(csv.number(static_cast<int>(c), gso::store::NonFinite::Accept));
    ++rows;
  }
  py::array_t<double> array({rows, columns});
  std::copy(values.begin(), values.end(), array.mutable_data());
  return py::make_tuple(csv.header(), array);
}

// For every column of the run's trace: (name, unit, meaning), from the schema its scene gives.
std::vector<std::tuple<std::string, std::string, std::string>> traceColumns(const std::string& run_dir) {
  // open_run has checked the run against its files (run_record); the record is read, not checked again.
  const gso::store::RunRecord record =
      gso::store::RunRecord::read(fs::path(run_dir) / gso::store::RunRecord::kCompleteFile);
  const auto scene = sceneOfRun(record, run_dir);
  const bool external = record.driver == "external";
  std::vector<std::tuple<std::string, std::string, std::string>> out;
  const gso::run::RecordSchema schema =
      gso::run::traceSchema(*scene, external ? gso::run::Driver::External : gso::run::Driver::Scene);
  for (const gso::ColumnGroup& g : schema.groups()) {
    for (const std::string& name : g.names()) out.emplace_back(name, g.unit, g.description);
  }
  return out;
}

// The run's record, as the one check of a run's files finds it (a trace cut short or another run's is refused); a
// diverged run's error.json.
std::string runRecordJson(const std::string& run_dir) {
  gso::store::RunCheck check = gso::store::checkRunFiles(run_dir);
  if (check.state == gso::store::RunCheck::State::Failed) return check.record->toJson().dump();
  return gso::store::completeRecord(std::move(check), run_dir).toJson().dump();
}

// What the command line's `gso run` does with --set, --seed and --duration, then the run itself.
std::string runScene(const py::object& scene_arg, const py::object& set, const py::object& seed,
                     const py::object& duration, const py::object& out) {
  const RunArguments a = runArguments(scene_arg, set, seed, duration, out);
  const auto scene = gso::run::openSceneWithFlags(a.scene, a.sets, a.seed, a.duration);
  gso::run::RunOptions options;
  options.out_dir = a.out.empty() ? "outputs/" + scene->params.name : a.out;
  options.background_trace = true;
  gso::run::RunResult r;
  {
    py::gil_scoped_release release;
    r = gso::run::runScene(*scene, options);
  }
  if (!r.ok) {
    throw Diverged(r.error + " (details in " + options.out_dir + "/error.json)");
  }
  return options.out_dir;
}

// gso.Simulation's native part: a scene and the run session stepping it, its motors set from Python.
class Simulation {
 public:
  // `state` and `parent`: a state() of a Simulation of the same scene and arguments, and that Simulation's
  // directory, to start from (run::RunOptions::start_state); None and None start at t = 0.
  Simulation(const py::object& scene, const py::object& set, const py::object& seed, const py::object& duration,
             const py::object& out, const py::object& state, const py::object& parent) {
    const RunArguments a = runArguments(scene, set, seed, duration, out);
    if (!state.is_none()) {
      if (!py::isinstance<py::bytes>(state)) {
        throw gso::UserError("gso.Simulation: state expects the bytes Simulation.state() gave, got " + typeName(state));
      }
      if (parent.is_none()) {
        throw gso::UserError("gso.Simulation: a state to start from needs parent, the directory of the run it is of");
      }
      options_.start_state = std::string(state.cast<py::bytes>());
      options_.branch_from = pathArgument(parent, "parent");
    } else if (!parent.is_none()) {
      throw gso::UserError("gso.Simulation: parent is the directory of the run a state is of; no state was given");
    }
    scene_ = gso::run::openSceneWithFlags(a.scene, a.sets, a.seed, a.duration);
    options_.out_dir = a.out.empty() ? "outputs/" + scene_->params.name : a.out;
    session_ = std::make_unique<gso::run::Session>(*scene_, options_, gso::run::Driver::External);
  }

  long long seed() const { return scene_->params.seed; }
  // What every seen sensor stays within, +- this: the sensor's own bound and the scene's noise's.
  double seenSensorBound() const {
    const gso::control::NoiseParams& n = scene_->params.noise;
    return gso::physics::kSensorBound + gso::control::ColoredUniformNoise::bound(n.strength, n.tau);
  }
  int numSensors() const { return session_->numSensors(); }
  int numMotors() const { return session_->numMotors(); }
  bool done() const { return !session_ || session_->done(); }
  const std::string& dir() const { return options_.out_dir; }

  py::dict observe() const {
    requireOpen();
    const gso::physics::Observation& o = session_->observation();
    auto array = [](const double* v, size_t n) {
      py::array_t<double> a(n);
      std::copy(v, v + n, a.mutable_data());
      return a;
    };
    py::dict d;
    d["t"] = o.time;
    d["sensors"] = array(session_->sensors().data(), session_->sensors().size());
    d["seen_sensors"] = array(session_->seenSensors().data(), session_->seenSensors().size());
    d["reward"] = session_->reward();
    d["position"] = array(o.position.data(), 3);
    d["quaternion"] = array(o.quaternion.data(), 4);
    d["velocity"] = array(o.velocity.data(), 3);
    d["omega"] = array(o.omega.data(), 3);
    d["sliders"] = array(o.sliders.data(), static_cast<size_t>(session_->robot().numSliders()));
    return d;
  }

  void step(const py::array_t<double, py::array::c_style | py::array::forcecast>& motors) {
    requireOpen();
    if (session_->done()) throw gso::UserError("gso.Simulation: the run is done (simulated to its duration)");
    if (motors.ndim() != 1 || motors.shape(0) != session_->numMotors()) {
      throw gso::UserError("gso.Simulation.step: expects " + std::to_string(session_->numMotors()) +
                           " motor values, got an array of shape " + shapeText(motors));
    }
    for (py::ssize_t i = 0; i < motors.shape(0); ++i) {
      if (!std::isfinite(motors.at(i))) {
        throw gso::UserError("gso.Simulation.step: motor " + std::to_string(i) + " is not a finite number");
      }
    }
    const std::vector<double> y(motors.data(), motors.data() + motors.shape(0));
    const Busy busy(busy_);
    try {
      py::gil_scoped_release release;
      session_->step(y.data());
    } catch (...) {
      session_.reset();  // a step that failed (a full disk) leaves no half-written run behind
      throw;
    }
    if (session_->diverged()) {
      const std::string why = session_->error();
      session_.reset();
      throw Diverged(why + " (details in " + options_.out_dir + "/error.json)");
    }
  }

  // The pending control step drawn by gso's off-screen renderer with the scene's video.* settings (camera, size),
  // as a height x width x 3 array of RGB bytes: a Gymnasium environment's rgb_array.
  py::array_t<std::uint8_t> render() {
    requireOpen();
    const Busy busy(busy_);
    const gso::render::VideoParams& v = scene_->params.video;
    if (!renderer_) {
      renderer_ = gso::render::loadVideoModule(videoModulePlaces())
                      .make_renderer(v.render, v.renderer == gso::render::RendererKind::Null);
    }
    const gso::physics::Observation& o = session_->observation();
    gso::Pose pose;
    pose.p = o.position;
    pose.q = o.quaternion;
    {
      py::gil_scoped_release release;
      renderer_->render(gso::physics::describe(session_->robot(), pose, o.sliders.data(), o.time), {}, image_);
    }
    py::array_t<std::uint8_t> out({image_.height, image_.width, 3});
    std::copy(image_.rgb.begin(), image_.rgb.end(), out.mutable_data());
    return out;
  }

  // Ends the run without recording it (the trace's temporary file goes).
  void abort() { session_.reset(); }

  // The run's whole state at the pending control step (run::Session::snapshot), as bytes.
  py::bytes state() {
    requireOpen();
    const Busy busy(busy_);
    return py::bytes(session_->snapshot());
  }

  // Back to a state this run gave (run::Session::restore); gso.Error for another run's, or a later one undone.
  void restore(const py::object& state) {
    requireOpen();
    if (!py::isinstance<py::bytes>(state)) {
      throw gso::UserError("gso.Simulation.restore: expects the bytes Simulation.state() gave, got " +
                           std::string(py::str(py::type::of(state).attr("__name__"))));
    }
    const Busy busy(busy_);
    session_->restore(std::string(state.cast<py::bytes>()));
  }

  // Writes meta.json; returns the run directory.
  std::string close() {
    requireOpen();
    const Busy busy(busy_);
    std::unique_ptr<gso::run::Session> session = std::move(session_);
    const gso::run::RunResult r = session->finish();
    if (!r.ok) throw Diverged(r.error + " (details in " + options_.out_dir + "/error.json)");
    return options_.out_dir;
  }

 private:
  void requireOpen() const {
    if (!session_) throw gso::UserError("gso.Simulation: the run is closed");
  }
  // The session is used by one call at a time: another thread's call while one runs without the GIL is refused.
  struct Busy {
    explicit Busy(bool& flag) : flag_(flag) {
      if (flag_) throw gso::UserError("gso.Simulation: used from two threads at once");
      flag_ = true;
    }
    ~Busy() { flag_ = false; }
    bool& flag_;
  };
  static std::string shapeText(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
    return s + (a.ndim() == 1 ? ",)" : ")");
  }

  std::unique_ptr<gso::Scene> scene_;  // outlives the session, which refers to it
  gso::run::RunOptions options_;
  std::unique_ptr<gso::run::Session> session_;
  bool busy_ = false;                                     // read and set with the GIL held
  std::unique_ptr<gso::render::FrameRenderer> renderer_;  // made by the first render()
  gso::render::Image image_;
};

// The options a batch and a sweep share (campaign::BatchOptions, SweepOptions), as their flags set them, each
// argument refused as its flag refuses it.
template <typename Options>
Options campaignOptions(const py::object& scene, const py::object& set, const py::object& runs, const py::object& seed0,
                        const py::object& jobs, const py::object& out, const gso::ParamTable& table) {
  Options o;
  o.scene_file = shippedScenes().resolve(pathArgument(scene, "scene"));
  o.overrides = overridesOf(set, table);
  o.runs = integerArgument(runs, "runs", 1, gso::store::kMaxRuns);
  o.seed0 = integerArgument(seed0, "seed0", 0, kMaxSeed);
  o.jobs = static_cast<int>(integerArgument(jobs, "jobs", 0, kMaxJobs));
  o.out_dir = pathArgument(out, "out");
  return o;
}

// What `gso batch` and `gso sweep` end with a non-zero status for, raised: runs another gso process holds (gso.Error:
// their tables are left to it or to gso merge) and runs that diverged (gso.DivergedError: the tables are written,
// each such run has its error.json).
void raiseUnfinished(const char* what, const std::string& out, long long busy, long long failed) {
  const std::string dir = gso::quoteValue(out);
  if (busy > 0) {
    throw gso::UserError(
        fmt::format("gso.{}: {} runs of {} are being run by another gso process; open it once that "
                    "one is done (or gso merge {})",
                    what, busy, dir, dir));
  }
  if (failed > 0) {
    throw Diverged(fmt::format("gso.{}: {} runs of {} diverged (each has its error.json; the tables are written)", what,
                               failed, dir));
  }
}

}  // namespace

PYBIND11_MODULE(_gso, m) {
  m.doc() = "gso's native part: its readers and runners (use the gso package)";
  m.attr("version") = std::string(gso::kVersion) + " (" + gso::kGitDescribe + ")";
  m.attr("trace_file") = gso::store::kTraceFile;  // a run directory's trace, as the store names it
  static py::exception<gso::UserError> error(m, "Error", PyExc_ValueError);
  static py::exception<Diverged> diverged(m, "DivergedError", error.ptr());
  static py::exception<gso::render::VideoModuleError> video_error(m, "VideoError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Diverged& e) {
      diverged(e.what());
    } catch (const gso::UserError& e) {
      error(e.what());
    } catch (const gso::render::VideoModuleError& e) {
      video_error(e.what());
    } catch (const gso::render::GlError& e) {
      video_error(e.what());
    } catch (const gso::render::VideoEncoderError& e) {
      video_error(e.what());
    }
  });
  m.def("video_module", [] {
    const std::string found = gso::render::findVideoModule(videoModulePlaces());
    return found.empty() ? std::optional<std::string>() : std::optional<std::string>(found);
  });
  m.def("video_module_places", &videoModulePlaces);
  m.def(
      "resolve_scene", [](const py::object& arg) { return shippedScenes().resolve(pathArgument(arg, "scene")); },
      py::arg("scene"));
  // A path as gso.run(out=) takes it, as the file name's bytes: for a caller that makes the directory itself.
  m.def(
      "path_argument",
      [](const py::object& path, const std::string& name) { return py::bytes(pathArgument(path, name)); },
      py::arg("path"), py::arg("name"));
  // A seed as gso.run(seed=) takes it, checked in full (an environment's reset refuses it before it changes).
  m.def(
      "seed_value",
      [](const py::object& seed) {
        const auto scene = gso::run::newScene();
        const std::optional<std::string> text = seedText(seed, scene->table);
        if (text) scene->table.applyValue("seed", *text, "--seed");
        return scene->params.seed;
      },
      py::arg("seed"));
  m.def("scenes_dir", [] {
    const std::string& d = shippedScenes().dir();
    return d.empty() ? std::optional<std::string>() : std::optional<std::string>(d);
  });
  // Loads the video module now (gso.VideoError when it cannot be), for a caller that will draw later.
  m.def("load_video_module", [] { gso::render::loadVideoModule(videoModulePlaces()); });

  py::class_<Simulation>(m, "Simulation")
      .def(py::init<const py::object&, const py::object&, const py::object&, const py::object&, const py::object&,
                    const py::object&, const py::object&>(),
           py::arg("scene"), py::arg("set"), py::arg("seed"), py::arg("duration"), py::arg("out"), py::arg("state"),
           py::arg("parent"))
      .def_property_readonly("seed", &Simulation::seed)
      .def_property_readonly("num_sensors", &Simulation::numSensors)
      .def_property_readonly("seen_sensor_bound", &Simulation::seenSensorBound)
      .def_property_readonly("num_motors", &Simulation::numMotors)
      .def_property_readonly("done", &Simulation::done)
      .def_property_readonly("dir", &Simulation::dir)
      .def("observe", &Simulation::observe)
      .def("step", &Simulation::step, py::arg("motors"))
      .def("render", &Simulation::render)
      .def("close", &Simulation::close)
      .def("abort", &Simulation::abort)
      .def("state", &Simulation::state)
      .def("restore", &Simulation::restore, py::arg("state"));

  // gso's random number generator (core/rng.h), so that a Python controller can draw what a C++ one would: a run's
  // streams are Rng(seed).split() for the robot, then the controller, then the sensor noise (run/loop.cpp).
  py::class_<gso::Rng>(m, "Rng")
      .def(py::init([](const py::object& seed) { return gso::Rng(rngSeed(seed)); }), py::arg("seed"))
      .def(
          "uniform",
          [](gso::Rng& rng, const py::object& lo, const py::object& hi) {
            return rng.uniform(realArgument(lo, "lo"), realArgument(hi, "hi"));
          },
          py::arg("lo"), py::arg("hi"))
      .def("uniform01", &gso::Rng::uniform01)
      .def("split", &gso::Rng::split);

  m.def(
      "read_trace", [](const py::object& file) { return readTraceArray(pathArgument(file, "file")); }, py::arg("file"));
  m.def(
      "read_table", [](const py::object& file) { return readTable(pathArgument(file, "file")); }, py::arg("file"));
  m.def(
      "trace_columns", [](const py::object& dir) { return traceColumns(pathArgument(dir, "dir")); },
      py::arg("run_dir"));
  m.def(
      "run_record", [](const py::object& dir) { return runRecordJson(pathArgument(dir, "dir")); }, py::arg("run_dir"));
  // The directory of a batch's run `index`, which must be one of its runs (a negative index named "run--01").
  m.def(
      "run_dir_name",
      [](const py::object& index, long long runs) {
        return gso::store::runDirName(integerArgument(index, "Batch.run: index", 0, runs - 1), runs);
      },
      py::arg("index"), py::arg("runs"));
  m.def(
      "batch_record",
      [](const py::object& dir) { return gso::store::BatchRecord::read(pathArgument(dir, "dir")).toJson().dump(); },
      py::arg("dir"));
  m.def(
      "batch_summary",
      [](const py::object& dir) { return gso::store::BatchSummary::read(pathArgument(dir, "dir")).toJson().dump(); },
      py::arg("dir"));
  m.def(
      "sweep_record",
      [](const py::object& dir) { return gso::store::SweepRecord::read(pathArgument(dir, "dir")).toJson().dump(); },
      py::arg("dir"));
  m.def("metrics", [] {
    std::vector<std::tuple<std::string, std::string, std::string>> out;
    for (const gso::store::Metric metric : gso::store::allMetrics()) {
      const gso::store::MetricInfo& info = gso::store::metricInfo(metric);
      out.emplace_back(info.name, info.unit, info.meaning);
    }
    return out;
  });
  m.def("run", &runScene, py::arg("scene"), py::arg("set"), py::arg("seed"), py::arg("duration"), py::arg("out"));
  m.def(
      "batch",
      [](const py::object& scene, const py::object& runs, const py::object& seed0, const py::object& jobs,
         const py::object& set, const py::object& out) {
        const auto o = campaignOptions<gso::campaign::BatchOptions>(scene, set, runs, seed0, jobs, out,
                                                                    gso::run::newScene()->table);
        gso::campaign::BatchResult r;
        {
          py::gil_scoped_release release;
          r = gso::campaign::runBatch(o);
        }
        raiseUnfinished("batch", o.out_dir, r.busy, r.failed);
      },
      py::arg("scene"), py::arg("runs"), py::arg("seed0"), py::arg("jobs"), py::arg("set"), py::arg("out"));
  m.def(
      "sweep",
      [](const py::object& scene, const py::object& grid, const py::object& runs, const py::object& seed0,
         const py::object& jobs, const py::object& set, const py::object& out) {
        const auto registry = gso::run::newScene();
        auto o = campaignOptions<gso::campaign::SweepOptions>(scene, set, runs, seed0, jobs, out, registry->table);
        o.grid = gridOf(grid, registry->table);
        gso::campaign::SweepResult r;
        {
          py::gil_scoped_release release;
          r = gso::campaign::runSweep(o);
        }
        raiseUnfinished("sweep", o.out_dir, r.busy, r.failed);
      },
      py::arg("scene"), py::arg("grid"), py::arg("runs"), py::arg("seed0"), py::arg("jobs"), py::arg("set"),
      py::arg("out"));
}
