#include "scene/scene_params.h"

#include "core/names.h"
#include "core/quote.h"

#include <algorithm>
#include <filesystem>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace gso {

namespace {

namespace lim = control::limits;

// A key whose range the module writes once (control/params.h, limits): the scene and the module's own check
// read the same bounds.
void addLimited(ParamTable& t, const control::Limit& l, double* target, const std::string& unit,
                const std::string& help) {
  t.addReal(l.key, target, l.lo, l.hi, unit, help);
}
void addLimited(ParamTable& t, const control::Limit& l, int* target, const std::string& unit, const std::string& help) {
  t.addInt(l.key, target, static_cast<int>(l.lo), static_cast<int>(l.hi), unit, help);
}

}  // namespace

void registerSceneParams(ParamTable& t, SceneParams& p, const RobotTypes& robot_types) {
  using namespace physics;
  using namespace control;
  using namespace render;
  const double inf = std::numeric_limits<double>::infinity();
  t.addString("name", &p.name, "scene name for outputs and video headers (default: the file's stem)");
  t.addDuration("duration", &p.duration, 0.0, 7 * 86400.0, "simulated time of the run (90s, 60m, 1h)");
  t.addInt("seed", &p.seed, 0, std::numeric_limits<long long>::max(), "",
           "seed of the run's one random number generator");

  auto& r = p.robot;
  t.addChoice("robot.type", &r.type, robot_types, "robot model: a registered robot (src/physics/robots/)");
  t.addReal("robot.diameter", &r.diameter, 0.05, 10.0, "m", "shell diameter (the barrel's length equals it)");
  t.addReal("robot.shell_mass", &r.shell_mass, 1e-3, 100.0, "kg",
            "mass of the shell (original sphere 0.3, original barrel 1.0)");
  t.addChoice("robot.shell_inertia", &r.shell_inertia, {{"solid", ShellInertia::Solid}, {"thin", ShellInertia::Thin}},
              "inertia of the shell: solid body as in the original ODE model, or a thin shell");
  t.addReal("robot.mass", &r.mass, 1e-3, 100.0, "kg", "mass of each internal (pendular) mass");
  t.addReal("robot.mass_radius", &r.mass_radius, 1e-3, 1.0, "m", "radius of each internal mass (drawing and inertia)");
  t.addReal("robot.range", &r.range, 0.0, 0.45, "",
            "mass travel as a fraction of the diameter: targets are y*range*diameter (code 0.15, paper text 0.25)");
  t.addReal("robot.stop_factor", &r.stop_factor, 1.0, 3.0, "",
            "joint stops at +-stop_factor*range*diameter (the original servo set 1.3)");
  t.addChoice("robot.slider_sign", &r.slider_sign,
              {{"shell_minus_mass", SliderSign::ShellMinusMass}, {"mass_minus_shell", SliderSign::MassMinusShell}},
              "how the servo counts the slider coordinate it drives to y*range*diameter: shell minus mass (the "
              "original's ODE slider; a positive motor moves the mass to the negative side of its axis) or mass minus "
              "shell (the mirrored robot)");
  t.addChoice("robot.servo.variant", &r.servo.variant,
              {{"pid_2006", ServoVariant::Pid2006},
               {"pid_2007_04", ServoVariant::Pid2007April},
               {"pid_2007_07", ServoVariant::Pid2007July}},
              "servo law: Dec-2006 SliderServo, April-2007 OneAxisServo (the paper's), or July-2007 PID");
  t.addReal("robot.servo.kp", &r.servo.kp, 0.0, 1e5, "N/m", "servo proportional gain");
  t.addReal("robot.servo.max_force", &r.servo.max_force, 0.0, 1e6, "N",
            "force clip of the 2007 laws (the original: kp x 1 m)");
  t.addReal("robot.servo.ki", &r.servo.ki, 0.0, 1e3, "1 or 1/s",
            "integral gain: static gain of the leaky integral (pid_2006, pid_2007_04); rate [1/s] (pid_2007_07)");
  t.addReal("robot.servo.integral_time", &r.servo.integral_time, 1e-4, 1e4, "s",
            "leak time constant of the integral (pid_2006, pid_2007_04; the original's 0.05 per 0.01-s step)");
  t.addChoice("robot.servo.integral_rule", &r.servo.integral_rule,
              {{"linear", IntegralRule::Linear}, {"held", IntegralRule::Held}},
              "how the integral takes the error over a physics step: linear from the last position (second order) or "
              "held at its end value (the original's per-step law at dt 0.01, first order)");
  t.addReal("robot.servo.kd", &r.servo.kd, 0.0, 100.0, "s",
            "derivative time: D = kd de/dt (2007 laws), D = -kd v (pid_2006); the April code's 10 per step = 0.1 s");
  t.addReal("robot.servo.kick_time", &r.servo.kick_time, 0.0, 1.0, "s",
            "the 2007 laws' derivative sees a target jump as a ramp over this time, so that the kick is the same at "
            "any physics step (0.01: the original's one-step kick at dt 0.01; 0: within one step at any dt)");
  t.addBool("robot.servo.enabled", &r.servo.enabled, "servos on (off: the masses slide freely)");
  t.addChoice("robot.initial.orientation", &r.initial_orientation,
              {{"identity", InitialOrientation::Identity}, {"random", InitialOrientation::Random}},
              "initial orientation: body axes on the resting axes, or random as the robot defines it (from the seed)");
  t.addRealList("robot.initial.position", &r.initial_position, -1e6, 1e6, 2, 2, "m", "initial x, y of the centre");

  auto& ph = p.physics;
  t.addReal("physics.dt", &ph.dt, 1e-5, 0.05, "s", "physics step (original 0.01)");
  t.addInt("physics.control_interval", &ph.control_interval, 1, 1000, "steps",
           "physics steps per control step (original sphere 2: controller at 50 Hz)");
  t.addReal("physics.gravity", &ph.gravity, 0.0, 100.0, "m/s^2", "gravity along -z");
  t.addReal("physics.max_energy", &ph.max_energy, 1.0, inf, "J",
            "a run whose mechanical energy exceeds this has diverged and stops with an error");
  t.addChoice(
      "physics.integrator", &ph.integrator, {{"momentum", Integrator::Momentum}, {"velocity", Integrator::Velocity}},
      "time stepping: semi-implicit Euler on the generalized momentum M(q)u, positions first (exchanges "
      "angular momentum between shell and masses exactly), or on the velocities (the form of ODE's dWorldStep)");
  t.addReal("physics.max_rotation_per_step", &ph.max_rotation_per_step, 1e-4, 10.0, "rad",
            "integrator velocity only: a physics step is split into substeps that turn the shell by at most this "
            "(fast spins)");
  auto& c = ph.contact;
  t.addChoice("physics.contact.normal", &c.normal,
              {{"implicit", NormalContact::Implicit},
               {"semi_implicit", NormalContact::SemiImplicit},
               {"explicit", NormalContact::Explicit}},
              "normal contact: implicit (a compliant constraint in the impulse solve, ODE's ERP/CFM; the step adds a "
              "damper of stiffness x dt), semi_implicit (the spring at the step's start, the damper implicit, in the "
              "same solve: no damping from the step; stable while dt sqrt(k/m) < 2; needs damping > 0) or explicit "
              "(the spring-damper force at the step's start)");
  t.addChoice("physics.contact.preset", &p.contact_preset,
              {{"none", ContactPreset::None},
               {"ode_foam_2007_04", ContactPreset::OdeFoam2007April},
               {"foam_2007_04", ContactPreset::Foam2007April}},
              "a named contact: none (the physics.contact keys as they stand), ode_foam_2007_04 (the April-2007 "
              "program's soft foam contact with ODE's rule: 952 N/m, 9.76 N s/m, the normal implicit, "
              "friction 1.6, slip 0.11 implicit, no rolling friction), or foam_2007_04 (the same contact as a "
              "continuous-time law: the damper 19.29 N s/m that ODE's implicit row has at dt 0.01, the spring "
              "semi_implicit, the slip trapezoidal); keys "
              "set explicitly win over the preset");
  t.addReal("physics.contact.stiffness", &c.stiffness, 10.0, 1e6, "N/m",
            "normal penalty spring per contact point (1.6 mm static sinking for the sphere)");
  t.addReal("physics.contact.damping", &c.damping, 0.0, 1e4, "N s/m", "normal damper per contact point");
  t.addReal("physics.contact.friction", &c.friction, 0.0, 100.0, "",
            "Coulomb friction coefficient (April 2007: foam 2 x plastic 0.8 = 1.6); 0 = frictionless");
  t.addReal("physics.contact.slip", &c.slip, 0.0, 10.0, "m/(N s)",
            "force-dependent slip (ODE's dContactSlip1/2): inside the friction cone the contact point slides at "
            "slip x tangential force (April 2007: 0.11; 0 = no slip)");
  t.addChoice(
      "physics.contact.slip_rule", &c.slip_rule,
      {{"trapezoidal", SlipRule::Trapezoidal}, {"implicit", SlipRule::Implicit}},
      "how a step integrates the slip's viscous law: trapezoidal (the mean of the slip velocities at the "
      "kick's start and end, second order, moving towards implicit Euler where the step is longer than twice the "
      "slip's relaxation time) or implicit (the velocity at the step's end, ODE's row: first order)");
  t.addReal("physics.contact.rolling_friction", &c.rolling_friction, 0.0, 100.0, "N m s",
            "rolling friction: torque -c*w on the shell while in contact (2007 code: none; later lpzrobots: 0.1)");
  t.addChoice("physics.contact.rolling_axes", &c.rolling_axes,
              {{"horizontal", RollingAxes::Horizontal}, {"all", RollingAxes::All}},
              "which components of w the rolling friction opposes");
  t.addReal("physics.contact.spin_damping", &c.spin_damping, 0.0, 100.0, "N m s",
            "torque -c*w_z when |w_z| exceeds the threshold (added to the code in Aug 2007 with 0.1; off here)");
  t.addReal("physics.contact.spin_damping_threshold", &c.spin_damping_threshold, 0.0, 100.0, "rad/s",
            "|w_z| above which spin damping acts");

  auto& k = p.controller;
  t.addChoice("controller.type", &k.type,
              {{"constant", ControllerType::Constant},
               {"sine", ControllerType::Sine},
               {"homeokinetic", ControllerType::Homeokinetic}},
              "what closes the loop");
  t.addRealList("controller.motors", &k.motors, -1.0, 1.0, 1, 3, "", "constant: motor values y, one per motor");
  t.addRealList("controller.amplitude", &k.amplitude, 0.0, 1.0, 1, 3, "", "sine: amplitude per motor");
  t.addRealList("controller.frequency", &k.frequency, 0.0, 100.0, 1, 3, "Hz", "sine: frequency per motor");
  t.addRealList("controller.phase", &k.phase, -100.0, 100.0, 1, 3, "rad", "sine: phase per motor");

  auto& h = k.homeokinetic;
  addLimited(t, lim::kEpsC, &h.epsC, "", "controller learning rate epsilon (Eq. 11; barrel 2006: 0.03)");
  addLimited(t, lim::kEpsA, &h.epsA, "", "world-model learning rate epsilon_M (Eq. 6; barrel 2006: 0.05)");
  addLimited(t, lim::kCInit, &h.cInit, "", "initial C = c_init * I (paper: I; 2006 barrel code: 0.5)");
  addLimited(t, lim::kBufferSize, &h.buffersize, "control steps",
             "warm-up: no learning during the first buffer_size steps (code: 50)");
  t.addBool("controller.zero_first_factor", &h.zero_first_factor,
            "the first learning step of an unguided run uses factor 0, as the code's reinforcefactor = 0 start");
  t.addChoice("controller.model_s", &h.model_s,
              {{"none", ModelSTerm::None}, {"paper_s", ModelSTerm::PaperS}, {"code_sd", ModelSTerm::CodeSD}},
              "world-model history term: none (barrel code), paper_s S(x_t - x_t-1) (Eq. 5), code_sd (sphere code)");
  addLimited(t, lim::kFactorB, &h.factorB, "", "extra factor for the model bias b learning (code 0.2)");
  addLimited(t, lim::kNoiseB, &h.noiseB, "", "white noise U(-noise_b, noise_b) on the b update (code 0.001)");
  addLimited(t, lim::kXi2AvgRate, &h.xi2_avg_rate, "",
             "rate of the running mean <xi^2> used by the outlier test (code 0.001)");
  addLimited(t, lim::kXi2AvgInit, &h.xi2_avg_init, "", "initial <xi^2> (code 0.2)");
  addLimited(t, lim::kModelClip, &h.model_clip, "", "clip of each model update entry (code 0.01)");
  addLimited(t, lim::kOutlierFactor, &h.outlier_factor, "",
             "skip the model update when xi^2 exceeds this times its running mean (code 5)");
  addLimited(t, lim::kSteps, &h.steps, "", "past steps summed in the C/h update (code 1; barrel 2006: 2)");
  t.addBool("controller.tanh_eta", &h.tanh_eta, "squash eta with tanh in the C/h update (code)");
  t.addBool("controller.clip_eta", &h.clip_eta, "clip eta to +-eta_clip (added to the code 18.10.2007)");
  addLimited(t, lim::kEtaClip, &h.eta_clip, "", "eta clip (code 0.5)");
  t.addBool("controller.clip_sigma", &h.clip_sigma, "clip sigma = tanh(eta) + v to +-1 (code)");
  t.addBool("controller.mittelwertsatz", &h.mittelwertsatz, "evaluate g' at clip3(z) + clip1(sigma) (code)");
  addLimited(t, lim::kRegularisation, &h.regularisation, "", "(R R^T + reg I)^-1 (code 0.001)");
  t.addBool("controller.clip_v", &h.clip_v, "clip v to +-v_clip (code from Oct 2007)");
  addLimited(t, lim::kVClip, &h.v_clip, "", "v clip (code 1)");
  addLimited(t, lim::kRootE, &h.rootE, "", "bit 1: controller, bit 2: model use the root-E normalisation (code 3)");
  addLimited(t, lim::kLogaE, &h.logaE, "", "bit 1: controller, bit 2: model use the log-E normalisation (code 0)");
  addLimited(t, lim::kPinvRegularisation, &h.pinv_regularisation, "",
             "eta = (A^T A + reg I)^-1 A^T xi (code 0; must be > 0 when there are fewer sensors than motors)");
  t.addBool("controller.squash_updates", &h.squash_updates, "clip the C and h updates (code)");
  addLimited(t, lim::kSquashSize, &h.squashsize, "", "C update clip; h uses 10x (code 0.01)");
  t.addChoice("controller.reward_factor", &k.reward_factor,
              {{"paper", RewardFactor::Paper},
               {"code_099", RewardFactor::Code099},
               {"code_095_linear", RewardFactor::Code095Linear}},
              "guidance (Eq. 12): paper 1 - tanh r; code_099 1 - 0.99 tanh r (HEAD); code_095_linear 1 - 0.95 r");

  auto& w = p.reward;
  t.addChoice(
      "reward.type", &w.type,
      {{"none", RewardParams::Type::None}, {"speed", RewardParams::Type::Speed}, {"spin", RewardParams::Type::Spin}},
      "reward r: none; speed r = |v|/scale - offset (Sec. 5.1); spin r = |w_z|/scale - offset (Sec. 5.2)");
  addLimited(t, lim::kRewardScale, &w.scale, "m/s or rad/s", "reward scale (paper 3; April-2007 speed code 4)");
  addLimited(t, lim::kRewardOffset, &w.offset, "", "reward offset (paper and code 1)");
  t.addBool("reward.squash", &w.squash, "extra tanh around r, as the April-2007 speed code (paper: no)");

  t.addReal("noise.strength", &p.noise.strength, 0.0, 10.0, "",
            "coloured uniform sensor noise strength s (sphere experiment 0.05; barrel 2006: 0.03; 0 = off)");
  t.addReal("noise.tau", &p.noise.tau, 1e-6, 1.0, "", "noise colour tau (sphere 0.25; barrel 2006: 0.05; 1 = white)");

  auto& v = p.video;
  t.addInt("video.width", &v.render.width, 16, 7680, "px", "video width (even for H.264)");
  t.addInt("video.height", &v.render.height, 16, 4320, "px", "video height (even for H.264)");
  t.addReal("video.fps", &v.fps, 1.0, 240.0, "1/s", "video frames per second");
  t.addReal("video.playback_speed", &v.playback_speed, 0.01, 1000.0, "",
            "simulated seconds per video second (e.g. 4 for a 60-minute run in 15 minutes)");
  t.addReal("video.start", &v.start, 0.0, 1e7, "s", "simulated time of the first frame");
  t.addReal("video.end", &v.end, 0.0, 1e7, "s", "simulated time of the last frame (0: the end of the run)");
  auto& e = v.encoder;
  t.addChoice("video.codec", &e.codec, {{"avc1", Codec::Avc1}, {"mp4v", Codec::Mp4v}},
              "avc1: H.264 through libx264 (falls back to mp4v with a warning); mp4v: MPEG-4 part 2");
  std::vector<std::string> presets(std::begin(render::kX264Presets), std::end(render::kX264Presets));
  t.addChoice("video.preset", &e.preset, presets,
              "H.264 speed/size trade-off (libx264 preset): faster presets make larger files at the same crf");
  t.addInt("video.crf", &e.crf, 0, 51, "", "H.264 constant rate factor: 0 lossless, 18 visually lossless, 23 good");
  t.addReal("video.keyframe_interval", &e.keyframe_interval, 1e-3, 60.0, "s",
            "time between keyframes: the granularity of seeking");
  t.addInt("video.encoder_threads", &e.threads, 1, 16, "",
           "libx264 threads; fixed rather than per machine so that a video file is the same anywhere");
  t.addInt("video.mp4v_quantiser", &e.mp4v_quantiser, 1, 31, "", "mp4v: fixed quantiser, 1 best .. 31");
  t.addChoice("video.renderer", &v.renderer, {{"osmesa", RendererKind::OSMesa}, {"blank", RendererKind::Null}},
              "osmesa: the pictures (llvmpipe); blank: plain frames without GL (the null renderer), to test the video "
              "pipeline");
  t.addBool("video.shadows", &v.render.shadows, "soft shadows from the sun");
  t.addInt("video.msaa", &v.render.msaa, 0, 8, "samples", "multisample anti-aliasing: 0 (off), 2, 4 or 8");
  t.addInt("video.supersample", &v.render.supersample, 1, 2, "",
           "render at this multiple of the size and filter down (2 needs msaa 0)");
  t.addBool("video.trail", &v.render.trail, "draw the recent path on the ground");
  t.addReal("video.trail_seconds", &v.trail_seconds, 0.0, 3600.0, "s", "length of the trail in time");
  t.addBool("video.overlay", &v.overlay, "strip charts of sensors, phi and speed, and a header");
  t.addReal("video.window", &v.window, 1.0, 3600.0, "s", "time window of the strip charts");
  t.addChoice("video.camera", &v.render.camera.mode,
              {{"chase", CameraMode::Chase}, {"fixed", CameraMode::Fixed}, {"top", CameraMode::Top}},
              "chase: follows the robot; fixed: from camera_eye to camera_target; top: straight down");
  t.addReal("video.camera_distance", &v.render.camera.distance, kCameraDistance.lo, kCameraDistance.hi, "m",
            "chase and top: eye distance");
  t.addReal("video.camera_elevation", &v.render.camera.elevation_deg, kCameraElevation.lo, kCameraElevation.hi, "deg",
            "chase: elevation");
  t.addReal("video.camera_azimuth", &v.render.camera.azimuth_deg, kCameraAzimuth.lo, kCameraAzimuth.hi, "deg",
            "chase: azimuth from +x");
  t.addReal("video.camera_fov", &v.render.camera.fov_deg, kCameraFov.lo, kCameraFov.hi, "deg",
            "vertical field of view");
  t.addRealList("video.camera_eye", &v.render.camera.eye, -1e6, 1e6, "m", "fixed camera position");
  t.addRealList("video.camera_target", &v.render.camera.target, -1e6, 1e6, "m", "fixed camera target");

  t.addInt("output.trace_every", &p.output.trace_every, 1, 1000000, "control steps",
           "write every k-th control step to trace.csv");
  t.addReal("output.trace_from", &p.output.trace_from, 0.0, 1e7, "s",
            "no trace.csv rows before this simulated time (the summary still uses every control step)");
  t.addDuration(
      "output.checkpoint_every", &p.output.checkpoint_every, 0.0, 1e7,
      "simulated time between checkpoints (checkpoint.bin), from which a batch resumes a killed run; 0: none");
}

Scene::Scene(const RobotTypes& robot_types) { registerSceneParams(table, params, robot_types); }

namespace {

// Well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF), so that every string a
// scene holds can go into JSON and a video's header.
bool validUtf8(const std::string& s) {
  size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    size_t n = 0;
    unsigned long cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      n = 1;
      cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      n = 2;
      cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      n = 3;
      cp = c & 0x07;
    } else {
      return false;
    }
    for (size_t k = 1; k <= n; ++k) {
      if (i + k >= s.size()) return false;
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    if ((n == 1 && cp < 0x80) || (n == 2 && cp < 0x800) || (n == 3 && cp < 0x10000) || cp > 0x10FFFF ||
        (cp >= 0xD800 && cp <= 0xDFFF)) {
      return false;
    }
    i += n + 1;
  }
  return true;
}

void checkStrings(const nlohmann::json& j, const std::string& path, const std::string& source) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      checkStrings(it.value(), path.empty() ? it.key() : path + "." + it.key(), source);
  } else if (j.is_array()) {
    for (const auto& v : j) checkStrings(v, path, source);
  } else if (j.is_string() && !validUtf8(j.get_ref<const std::string&>())) {
    throw ParamError(fmt::format("{}key '{}' is not valid UTF-8 text", source.empty() ? "" : source + ": ", path));
  }
}

}  // namespace

std::vector<std::pair<std::string, std::string>> contactPresetValues(ContactPreset preset) {
  if (preset == ContactPreset::None) return {};
  // lpzrobots' substances of April 2007 (osg/substance.cpp, 81514274), the Sphere's foam(0.1) on the ground's
  // plastic(0.8): kp = 100 h1 h2 / (h1 + h2) = 100 x 0.1 x 2 / 2.1 and kd = 10 ((1 - e1) h2 + (1 - e2) h1) /
  // (h1 + h2) = 10 x (2 + 0.5 x 0.1) / 2.1, soft_erp = kp / (kp + kd), soft_cfm = 1 / (kp + kd). ODE's soft
  // contact is the spring k = erp / (dt cfm) = kp / dt and the damper c = (1 - erp) / cfm = kd; at the program's
  // dt of 0.01 s that is 952.38 N/m and 9.762 N s/m. mu = roughness 2 x 0.8; slip = foam 0.1 + plastic 0.01.
  //
  // ODE takes the spring at the step's end (implicit Euler), which is the spring at its start and a damper of
  // k dt = kp more: foam_2007_04 is that contact as the continuous-time law it is at the program's dt, the damper
  // kd + kp = 19.29 N s/m with the spring at the step's start (semi_implicit), so that it is the same contact at
  // any step (docs/model.md §3). ODE's slip is implicit Euler too (its CFM); foam_2007_04 takes the slip's viscous
  // law by the trapezoidal rule, second order (physics.contact.slip_rule).
  const double kp = 100.0 * 0.1 * 2.0 / 2.1;
  const double kd = 10.0 * (1.0 * 2.0 + 0.5 * 0.1) / 2.1;
  const bool ode = preset == ContactPreset::OdeFoam2007April;
  return {{"physics.contact.normal", ode ? "implicit" : "semi_implicit"},
          {"physics.contact.stiffness", fmt::format("{}", kp / 0.01)},
          {"physics.contact.damping", fmt::format("{}", ode ? kd : kd + kp)},
          {"physics.contact.friction", fmt::format("{}", 2.0 * 0.8)},
          {"physics.contact.slip", fmt::format("{}", 0.1 + 0.01)},
          {"physics.contact.slip_rule", ode ? "implicit" : "trapezoidal"},
          {"physics.contact.rolling_friction", "0"},
          {"physics.contact.spin_damping", "0"}};
}

namespace {

// Each key of the scene's contact preset that neither the file nor an override set takes the preset's value.
void applyContactPreset(Scene& scene) {
  for (const auto& [key, value] : contactPresetValues(scene.params.contact_preset)) {
    if (scene.table.origin(key).empty()) scene.table.applyValue(key, value, "physics.contact.preset");
  }
}

}  // namespace

void loadScene(Scene& scene, const std::string& file, const std::vector<std::string>& overrides) {
  loadSceneText(scene, file, file.empty() ? "" : ParamTable::readYamlFile(file), overrides);
}

void loadSceneText(Scene& scene, const std::string& file, const std::string& text,
                   const std::vector<std::string>& overrides) {
  scene.file = file;
  if (!file.empty()) scene.table.loadYamlString(text, file);
  for (const auto& o : overrides) scene.table.applyOverride(o);
  applyContactPreset(scene);
  if (scene.params.name.empty() && !file.empty()) {
    scene.params.name = std::filesystem::path(file).stem().string();
  }
  checkStrings(scene.table.toJson(), "", file);
  // A scene name names output directories (outputs/NAME): a name, never a path (core/names.h, the one name rule).
  const std::string& name = scene.params.name;
  if (!name.empty() && !isPlainName(name)) {
    throw ParamError(fmt::format("{}key 'name' = {} is not a plain name ({})", file.empty() ? "" : file + ": ",
                                 quoteValue(name), kPlainNameRule));
  }
}

}  // namespace gso
