#include "scene/scene_params.h"

#include <filesystem>
#include <limits>

namespace gso {

void registerSceneParams(ParamTable& t, SceneParams& p) {
  const double inf = std::numeric_limits<double>::infinity();
  t.addString("name", &p.name, "", "scene name for outputs and video headers (default: the file's stem)");
  t.addDuration("duration", &p.duration, 60.0, 0.0, 7 * 86400.0, "simulated time of the run (90s, 60m, 1h)");
  t.addInt("seed", &p.seed, 0, 0, std::numeric_limits<long long>::max(), "",
           "seed of the run's one random number generator");

  auto& r = p.robot;
  t.addChoice("robot.type", &r.type, "sphere", {"sphere", "barrel"}, "robot model");
  t.addReal("robot.diameter", &r.diameter, 1.0, 0.05, 10.0, "m", "shell diameter (the barrel's length equals it)");
  t.addReal("robot.shell_mass", &r.shell_mass, 0.3, 1e-3, 100.0, "kg",
            "mass of the shell (original sphere 0.3, original barrel 1.0)");
  t.addChoice("robot.shell_inertia", &r.shell_inertia, "solid", {"solid", "thin"},
              "inertia of the shell: solid body as in the original ODE model, or a thin shell");
  t.addReal("robot.mass", &r.mass, 1.0, 1e-3, 100.0, "kg", "mass of each internal (pendular) mass");
  t.addReal("robot.mass_radius", &r.mass_radius, 1.0 / 14.0, 1e-3, 1.0, "m",
            "radius of each internal mass (drawing and inertia)");
  t.addReal("robot.range", &r.range, 0.15, 0.0, 0.45, "",
            "mass travel as a fraction of the diameter: targets are y*range*diameter (code 0.15, paper text 0.25)");
  t.addReal("robot.stop_factor", &r.stop_factor, 1.3, 1.0, 3.0, "",
            "joint stops at +-stop_factor*range*diameter (the original servo set 1.3)");
  t.addChoice("robot.servo.variant", &r.servo.variant, "pid_2007_04", {"pid_2006", "pid_2007_04", "pid_2007_07"},
              "servo law: Dec-2006 SliderServo, April-2007 OneAxisServo (the paper's), or July-2007 PID");
  t.addReal("robot.servo.kp", &r.servo.kp, 150.0, 0.0, 1e5, "N/m", "servo proportional gain; also the force clip");
  t.addReal("robot.servo.ki", &r.servo.ki, 1.0, 0.0, 1e3, "", "servo integral gain");
  t.addReal("robot.servo.kd", &r.servo.kd, 10.0, 0.0, 1e3, "",
            "servo derivative gain (pid_2007_04: per physics step; pid_2006: s; pid_2007_07: s)");
  t.addBool("robot.servo.enabled", &r.servo.enabled, true, "servos on (off: the masses slide freely)");
  t.addChoice("robot.initial.orientation", &r.initial_orientation, "identity", {"identity", "random"},
              "initial orientation: body axes on the world axes, or uniformly random (from the seed)");
  t.addRealList("robot.initial.position", &r.initial_position, {0.0, 0.0}, -1e6, 1e6, 2, 2, "m",
                "initial x, y of the centre");

  auto& ph = p.physics;
  t.addReal("physics.dt", &ph.dt, 0.01, 1e-5, 0.05, "s", "physics step (original 0.01)");
  t.addInt("physics.control_interval", &ph.control_interval, 2, 1, 1000, "steps",
           "physics steps per control step (original sphere 2: controller at 50 Hz)");
  t.addReal("physics.gravity", &ph.gravity, 9.81, 0.0, 100.0, "m/s^2", "gravity along -z");
  t.addReal("physics.max_energy", &ph.max_energy, 1e4, 1.0, inf, "J",
            "a run whose mechanical energy exceeds this has diverged and stops with an error");
  auto& c = ph.contact;
  t.addReal("physics.contact.stiffness", &c.stiffness, 2e4, 10.0, 1e6, "N/m",
            "normal penalty spring per contact point (1.6 mm static sinking for the sphere)");
  t.addReal("physics.contact.damping", &c.damping, 100.0, 0.0, 1e4, "N s/m", "normal damper per contact point");
  t.addReal("physics.contact.friction", &c.friction, 1.6, 0.0, 100.0, "",
            "Coulomb friction coefficient (April 2007: foam 2 x plastic 0.8 = 1.6); 0 = frictionless");
  t.addReal("physics.contact.rolling_friction", &c.rolling_friction, 0.1, 0.0, 100.0, "N m s",
            "rolling friction: torque -c*w on the shell while in contact (2007 code: none; later lpzrobots: 0.1)");
  t.addChoice("physics.contact.rolling_axes", &c.rolling_axes, "horizontal", {"horizontal", "all"},
              "which components of w the rolling friction opposes");
  t.addReal("physics.contact.spin_damping", &c.spin_damping, 0.0, 0.0, 100.0, "N m s",
            "torque -c*w_z when |w_z| exceeds the threshold (added to the code in Aug 2007 with 0.1; off here)");
  t.addReal("physics.contact.spin_damping_threshold", &c.spin_damping_threshold, 0.2, 0.0, 100.0, "rad/s",
            "|w_z| above which spin damping acts");

  auto& k = p.controller;
  t.addChoice("controller.type", &k.type, "sine", {"constant", "sine"}, "what closes the loop");
  t.addRealList("controller.motors", &k.motors, {0.0, 0.0, 0.0}, -1.0, 1.0, 1, 3, "",
                "constant: motor values y, one per motor");
  t.addRealList("controller.amplitude", &k.amplitude, {0.8, 0.8, 0.8}, 0.0, 1.0, 1, 3, "",
                "sine: amplitude per motor");
  t.addRealList("controller.frequency", &k.frequency, {0.25, 0.15, 0.2}, 0.0, 100.0, 1, 3, "Hz",
                "sine: frequency per motor");
  t.addRealList("controller.phase", &k.phase, {0.0, 1.0, 2.0}, -100.0, 100.0, 1, 3, "rad",
                "sine: phase per motor");

  t.addInt("output.trace_every", &p.output.trace_every, 1, 1, 1000000, "control steps",
           "write every k-th control step to trace.csv");
}

void loadScene(Scene& scene, const std::string& file, const std::vector<std::string>& overrides) {
  registerSceneParams(scene.table, scene.params);
  scene.file = file;
  if (!file.empty()) scene.table.loadYamlFile(file);
  for (const auto& o : overrides) scene.table.applyOverride(o);
  if (scene.params.name.empty() && !file.empty()) {
    scene.params.name = std::filesystem::path(file).stem().string();
  }
}

}  // namespace gso
