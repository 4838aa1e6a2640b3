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
  t.addReal("physics.max_rotation_per_step", &ph.max_rotation_per_step, 0.05, 1e-4, 10.0, "rad",
            "a physics step is split into substeps that turn the shell by at most this (fast spins)");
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
  t.addChoice("controller.type", &k.type, "sine", {"constant", "sine", "homeokinetic"}, "what closes the loop");
  t.addRealList("controller.motors", &k.motors, {0.0, 0.0, 0.0}, -1.0, 1.0, 1, 3, "",
                "constant: motor values y, one per motor");
  t.addRealList("controller.amplitude", &k.amplitude, {0.8, 0.8, 0.8}, 0.0, 1.0, 1, 3, "",
                "sine: amplitude per motor");
  t.addRealList("controller.frequency", &k.frequency, {0.25, 0.15, 0.2}, 0.0, 100.0, 1, 3, "Hz",
                "sine: frequency per motor");
  t.addRealList("controller.phase", &k.phase, {0.0, 1.0, 2.0}, -100.0, 100.0, 1, 3, "rad",
                "sine: phase per motor");

  auto& h = k.homeokinetic;
  t.addReal("controller.eps_c", &h.epsC, 0.1, 0.0, 10.0, "", "controller learning rate epsilon (Eq. 11; barrel 2006: 0.03)");
  t.addReal("controller.eps_a", &h.epsA, 0.1, 0.0, 10.0, "", "world-model learning rate epsilon_M (Eq. 6; barrel 2006: 0.05)");
  t.addReal("controller.c_init", &h.cInit, 1.0, -10.0, 10.0, "", "initial C = c_init * I (paper: I; 2006 barrel code: 0.5)");
  t.addInt("controller.buffer_size", &k.buffer_size, 50, 0, 100000, "control steps",
           "warm-up: no learning during the first buffer_size steps (code: 50)");
  t.addBool("controller.zero_first_factor", &h.zero_first_factor, true,
            "the first learning step of an unguided run uses factor 0, as the code's reinforcefactor = 0 start");
  t.addChoice("controller.model_s", &k.model_s, "code_sd", {"none", "paper_s", "code_sd"},
              "world-model history term: none (barrel code), paper_s S(x_t - x_t-1) (Eq. 5), code_sd (sphere code)");
  t.addReal("controller.factor_b", &h.factorB, 0.2, 0.0, 10.0, "", "extra factor for the model bias b learning (code 0.2)");
  t.addReal("controller.noise_b", &h.noiseB, 0.001, 0.0, 1.0, "", "white noise U(-noise_b, noise_b) on the b update (code 0.001)");
  t.addReal("controller.model_clip", &h.model_clip, 0.01, 0.0, 10.0, "", "clip of each model update entry (code 0.01)");
  t.addReal("controller.outlier_factor", &h.outlier_factor, 5.0, 1.0, 1e6, "",
            "skip the model update when xi^2 exceeds this times its running mean (code 5)");
  t.addInt("controller.steps", &k.steps, 1, 1, 1000, "", "past steps summed in the C/h update (code 1; barrel 2006: 2)");
  t.addBool("controller.tanh_eta", &h.tanh_eta, true, "squash eta with tanh in the C/h update (code)");
  t.addBool("controller.clip_eta", &h.clip_eta, true, "clip eta to +-eta_clip (added to the code 18.10.2007)");
  t.addReal("controller.eta_clip", &h.eta_clip, 0.5, 1e-6, 100.0, "", "eta clip (code 0.5)");
  t.addBool("controller.clip_sigma", &h.clip_sigma, true, "clip sigma = tanh(eta) + v to +-1 (code)");
  t.addBool("controller.mittelwertsatz", &h.mittelwertsatz, true, "evaluate g' at clip3(z) + clip1(sigma) (code)");
  t.addReal("controller.regularisation", &h.regularisation, 0.001, 0.0, 1.0, "", "(R R^T + reg I)^-1 (code 0.001)");
  t.addBool("controller.clip_v", &h.clip_v, true, "clip v to +-v_clip (code from Oct 2007)");
  t.addReal("controller.v_clip", &h.v_clip, 1.0, 1e-6, 100.0, "", "v clip (code 1)");
  t.addInt("controller.root_e", &k.root_e, 3, 0, 3, "", "bit 1: controller, bit 2: model use the root-E normalisation (code 3)");
  t.addInt("controller.loga_e", &k.loga_e, 0, 0, 3, "", "bit 1: controller, bit 2: model use the log-E normalisation (code 0)");
  t.addBool("controller.squash_updates", &h.squash_updates, true, "clip the C and h updates (code)");
  t.addReal("controller.squashsize", &h.squashsize, 0.01, 1e-9, 10.0, "", "C update clip; h uses 10x (code 0.01)");
  t.addChoice("controller.reward_factor", &k.reward_factor, "paper", {"paper", "code_099", "code_095_linear"},
              "guidance (Eq. 12): paper 1 - tanh r; code_099 1 - 0.99 tanh r (HEAD); code_095_linear 1 - 0.95 r");

  auto& w = p.reward;
  t.addChoice("reward.type", &w.type, "none", {"none", "speed", "spin"},
              "reward r: none; speed r = |v|/scale - offset (Sec. 5.1); spin r = |w_z|/scale - offset (Sec. 5.2)");
  t.addReal("reward.scale", &w.scale, 3.0, 1e-6, 1e6, "m/s or rad/s", "reward scale (paper 3; April-2007 speed code 4)");
  t.addReal("reward.offset", &w.offset, 1.0, -1e6, 1e6, "", "reward offset (paper and code 1)");
  t.addBool("reward.squash", &w.squash, false, "extra tanh around r, as the April-2007 speed code (paper: no)");

  t.addReal("noise.strength", &p.noise.strength, 0.05, 0.0, 10.0, "",
            "coloured uniform sensor noise strength s (sphere experiment 0.05; barrel 2006: 0.03; 0 = off)");
  t.addReal("noise.tau", &p.noise.tau, 0.25, 1e-6, 1.0, "", "noise colour tau (sphere 0.25; barrel 2006: 0.05; 1 = white)");

  auto& v = p.video;
  t.addInt("video.width", &v.width, 1280, 16, 7680, "px", "video width (even for H.264)");
  t.addInt("video.height", &v.height, 720, 16, 4320, "px", "video height (even for H.264)");
  t.addReal("video.fps", &v.fps, 30.0, 1.0, 240.0, "1/s", "video frames per second");
  t.addReal("video.playback_speed", &v.playback_speed, 1.0, 0.01, 1000.0, "",
            "simulated seconds per video second (e.g. 4 for a 60-minute run in 15 minutes)");
  t.addReal("video.start", &v.start, 0.0, 0.0, 1e7, "s", "simulated time of the first frame");
  t.addReal("video.end", &v.end, 0.0, 0.0, 1e7, "s", "simulated time of the last frame (0: the end of the run)");
  t.addChoice("video.codec", &v.codec, "avc1", {"avc1", "mp4v"},
              "avc1: H.264 (falls back to mp4v with a warning); mp4v: MPEG-4 part 2, faster to encode");
  t.addBool("video.shadows", &v.shadows, true, "soft shadows from the sun");
  t.addInt("video.msaa", &v.msaa, 4, 0, 8, "samples", "multisample anti-aliasing: 0 (off), 2, 4 or 8");
  t.addBool("video.trail", &v.trail, true, "draw the recent path on the ground");
  t.addReal("video.trail_seconds", &v.trail_seconds, 20.0, 0.0, 3600.0, "s", "length of the trail in time");
  t.addBool("video.overlay", &v.overlay, true, "strip charts of sensors, phi and speed, and a header");
  t.addReal("video.window", &v.window, 30.0, 1.0, 3600.0, "s", "time window of the strip charts");
  t.addChoice("video.camera", &v.camera, "chase", {"chase", "fixed", "top"},
              "chase: follows the robot; fixed: from camera_eye to camera_target; top: straight down");
  t.addReal("video.camera_distance", &v.camera_distance, 4.0, 0.1, 1000.0, "m", "chase and top: eye distance");
  t.addReal("video.camera_elevation", &v.camera_elevation, 25.0, -89.0, 89.0, "deg", "chase: elevation");
  t.addReal("video.camera_azimuth", &v.camera_azimuth, -60.0, -360.0, 360.0, "deg", "chase: azimuth from +x");
  t.addReal("video.camera_fov", &v.camera_fov, 45.0, 5.0, 150.0, "deg", "vertical field of view");
  t.addRealList("video.camera_eye", &v.camera_eye, {4.0, -4.0, 2.5}, -1e6, 1e6, 3, 3, "m", "fixed camera position");
  t.addRealList("video.camera_target", &v.camera_target, {0.0, 0.0, 0.5}, -1e6, 1e6, 3, 3, "m",
                "fixed camera target");

  t.addInt("output.trace_every", &p.output.trace_every, 1, 1, 1000000, "control steps",
           "write every k-th control step to trace.csv");
}

control::HomeokineticParams toControl(const SceneParams& p) {
  control::HomeokineticParams h = p.controller.homeokinetic;
  const ControllerParams& k = p.controller;
  h.buffersize = static_cast<int>(k.buffer_size);
  h.steps = static_cast<int>(k.steps);
  h.rootE = static_cast<int>(k.root_e);
  h.logaE = static_cast<int>(k.loga_e);
  h.model_s = k.model_s == "none"      ? control::ModelSTerm::None
              : k.model_s == "paper_s" ? control::ModelSTerm::PaperS
                                       : control::ModelSTerm::CodeSD;
  if (p.reward.type == "none") {
    h.reward_factor = control::RewardFactor::None;
  } else {
    h.reward_factor = k.reward_factor == "paper"      ? control::RewardFactor::Paper
                      : k.reward_factor == "code_099" ? control::RewardFactor::Code099
                                                      : control::RewardFactor::Code095Linear;
  }
  return h;
}

control::RewardParams toControlReward(const SceneParams& p) {
  control::RewardParams r;
  r.type = p.reward.type == "speed"  ? control::RewardParams::Type::Speed
           : p.reward.type == "spin" ? control::RewardParams::Type::Spin
                                     : control::RewardParams::Type::None;
  r.scale = p.reward.scale;
  r.offset = p.reward.offset;
  r.squash = p.reward.squash;
  return r;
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
