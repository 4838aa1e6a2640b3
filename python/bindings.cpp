// The gso Python module's native part (_gso): the project's own readers, runners and checks, called from Python.
// Every record is read by the store's readers (store/records.h), so a damaged file raises the message the command
// line prints; runs, batches and sweeps go through the same functions as `gso run`, `gso batch` and `gso sweep`,
// with the GIL released while they simulate. The Python package (python/gso/__init__.py) builds the pandas
// DataFrames from what this returns.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <dlfcn.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "campaign/batch.h"
#include "campaign/sweep.h"
#include "core/error.h"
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
  const gso::store::RunRecord record = gso::store::requireCompleteRun(run_dir);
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
  const gso::store::RunCheck check = gso::store::checkRunFiles(run_dir);
  if (check.state == gso::store::RunCheck::State::Failed) return check.record->toJson().dump();
  return gso::store::requireCompleteRun(run_dir).toJson().dump();
}

// What the command line's `gso run` does with --set, --seed and --duration, then the run itself.
std::string runScene(const std::string& scene_file, const std::vector<std::string>& sets,
                     const std::optional<std::string>& seed, const std::optional<std::string>& duration,
                     const std::string& out) {
  const auto scene = gso::run::openSceneWithFlags(scene_file, sets, seed, duration);
  gso::run::RunOptions options;
  options.out_dir = out.empty() ? "outputs/" + scene->params.name : out;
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
  Simulation(const std::string& scene_file, const std::vector<std::string>& sets,
             const std::optional<std::string>& seed, const std::optional<std::string>& duration,
             const std::string& out) {
    scene_ = gso::run::openSceneWithFlags(scene_file, sets, seed, duration);
    options_.out_dir = out.empty() ? "outputs/" + scene_->params.name : out;
    session_ = std::make_unique<gso::run::Session>(*scene_, options_, gso::run::Driver::External);
  }

  long long seed() const { return scene_->params.seed; }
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

// The options a batch and a sweep share (campaign::BatchOptions, SweepOptions), as their flags set them.
template <typename Options>
Options campaignOptions(const std::string& scene, const std::vector<std::string>& sets, long long runs, long long seed0,
                        int jobs, const std::string& out) {
  Options o;
  o.scene_file = scene;
  o.overrides = sets;
  o.runs = runs;
  o.seed0 = seed0;
  o.jobs = jobs;
  o.out_dir = out;
  return o;
}

py::dict batchResult(const gso::campaign::BatchResult& r) {
  py::dict d;
  d["complete"] = r.complete;
  d["failed"] = r.failed;
  d["kept"] = r.skipped_existing;
  d["summarised"] = r.summarised;
  return d;
}

}  // namespace

PYBIND11_MODULE(_gso, m) {
  m.doc() = "gso's native part: its readers and runners (use the gso package)";
  m.attr("version") = std::string(gso::kVersion) + " (" + gso::kGitDescribe + ")";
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
      "resolve_scene", [](const std::string& arg) { return shippedScenes().resolve(arg); }, py::arg("scene"));
  m.def("scenes_dir", [] {
    const std::string& d = shippedScenes().dir();
    return d.empty() ? std::optional<std::string>() : std::optional<std::string>(d);
  });
  // Loads the video module now (gso.VideoError when it cannot be), for a caller that will draw later.
  m.def("load_video_module", [] { gso::render::loadVideoModule(videoModulePlaces()); });

  py::class_<Simulation>(m, "Simulation")
      .def(py::init<const std::string&, const std::vector<std::string>&, const std::optional<std::string>&,
                    const std::optional<std::string>&, const std::string&>(),
           py::arg("scene"), py::arg("sets"), py::arg("seed"), py::arg("duration"), py::arg("out"))
      .def_property_readonly("seed", &Simulation::seed)
      .def_property_readonly("num_sensors", &Simulation::numSensors)
      .def_property_readonly("num_motors", &Simulation::numMotors)
      .def_property_readonly("done", &Simulation::done)
      .def_property_readonly("dir", &Simulation::dir)
      .def("observe", &Simulation::observe)
      .def("step", &Simulation::step, py::arg("motors"))
      .def("render", &Simulation::render)
      .def("close", &Simulation::close)
      .def("abort", &Simulation::abort);

  // gso's random number generator (core/rng.h), so that a Python controller can draw what a C++ one would: a run's
  // streams are Rng(seed).split() for the robot, then the controller, then the sensor noise (run/loop.cpp).
  py::class_<gso::Rng>(m, "Rng")
      .def(py::init<std::uint64_t>(), py::arg("seed"))
      .def("uniform", &gso::Rng::uniform, py::arg("lo"), py::arg("hi"))
      .def("uniform01", &gso::Rng::uniform01)
      .def("split", &gso::Rng::split);

  m.def("read_trace", &readTraceArray, py::arg("file"));
  m.def("read_table", &readTable, py::arg("file"));
  m.def("trace_columns", &traceColumns, py::arg("run_dir"));
  m.def("run_record", &runRecordJson, py::arg("run_dir"));
  m.def("run_dir_name", &gso::store::runDirName, py::arg("index"), py::arg("runs"));
  m.def("batch_record", [](const std::string& dir) { return gso::store::BatchRecord::read(dir).toJson().dump(); });
  m.def("batch_summary", [](const std::string& dir) { return gso::store::BatchSummary::read(dir).toJson().dump(); });
  m.def("sweep_record", [](const std::string& dir) { return gso::store::SweepRecord::read(dir).toJson().dump(); });
  m.def("metrics", [] {
    std::vector<std::tuple<std::string, std::string, std::string>> out;
    for (int i = 0; i <= static_cast<int>(gso::store::Metric::ReversalIntervalCv); ++i) {
      const gso::store::MetricInfo& info = gso::store::metricInfo(static_cast<gso::store::Metric>(i));
      out.emplace_back(info.name, info.unit, info.meaning);
    }
    return out;
  });
  m.def("run", &runScene, py::arg("scene"), py::arg("sets"), py::arg("seed"), py::arg("duration"), py::arg("out"));
  m.def(
      "batch",
      [](const std::string& scene, long long runs, long long seed0, int jobs, const std::vector<std::string>& sets,
         const std::string& out) {
        const auto o = campaignOptions<gso::campaign::BatchOptions>(scene, sets, runs, seed0, jobs, out);
        gso::campaign::BatchResult r;
        {
          py::gil_scoped_release release;
          r = gso::campaign::runBatch(o);
        }
        return batchResult(r);
      },
      py::arg("scene"), py::arg("runs"), py::arg("seed0"), py::arg("jobs"), py::arg("sets"), py::arg("out"));
  m.def(
      "sweep",
      [](const std::string& scene, const std::vector<std::string>& grid, long long runs, long long seed0, int jobs,
         const std::vector<std::string>& sets, const std::string& out) {
        auto o = campaignOptions<gso::campaign::SweepOptions>(scene, sets, runs, seed0, jobs, out);
        for (const std::string& g : grid) o.grid.push_back(gso::campaign::parseGridAxis(g));
        gso::campaign::SweepResult r;
        {
          py::gil_scoped_release release;
          r = gso::campaign::runSweep(o);
        }
        py::dict d;
        d["cells"] = r.cells;
        d["complete"] = r.complete;
        d["failed"] = r.failed;
        d["kept"] = r.kept;
        d["summarised"] = r.summarised;
        return d;
      },
      py::arg("scene"), py::arg("grid"), py::arg("runs"), py::arg("seed0"), py::arg("jobs"), py::arg("sets"),
      py::arg("out"));
}
