// The three manoeuvres of the ODE check (bench/ode-check), shared by its two programs so that ODE 0.16 and gso
// run the same Sphere through the same motions and measure them the same way (docs/model.md §3, "gso against
// ODE"). Standard library only: each program supplies its engine through the Engine interface.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace ode_check {

constexpr double kDt = 0.01;             // [s] the April-2007 program's physics step
constexpr double kControlPeriod = 0.02;  // [s] targets change at 50 Hz
constexpr double kRadius = 0.5;          // [m]
constexpr double kTravel = 0.15;         // [m] range 0.15 x diameter 1
constexpr double kSlipThreshold = 0.1;   // [m/s] a contact point sliding faster than this counts as slipping

// What an engine reports after each physics step.
struct StepState {
  std::array<double, 3> velocity{};  // shell centre [m/s]
  std::array<double, 3> omega{};     // shell [rad/s]
  double energy = 0.0;               // [J] kinetic + gravitational (+ contact spring)
  bool touching = false;
  double slip_speed = 0.0;  // [m/s] tangential speed of the shell's material point at the contact
  double slip_power = 0.0;  // [W] taken out by friction, -F_t . v_t
  double depth = 0.0;       // [m] the deepest compression of the contact, as found at the step's start
};

class Engine {
 public:
  virtual ~Engine() = default;
  // A fresh Sphere at rest at its resting depth, body axes on the world axes; `fixed_masses`: the masses are
  // welded at the centre (no servo), otherwise held by the April-2007 servo.
  virtual void reset(bool fixed_masses) = 0;
  virtual void setRolling(double speed) = 0;  // rolling along +x without slip: v = (speed, 0, 0), w_y = speed / R
  virtual void setTargets(const std::array<double, 3>& targets) = 0;  // [m] servo targets
  virtual StepState step() = 0;
  virtual double dt() const = 0;  // [s] the physics step
};

inline double speedOf(const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

// (a) and (b): rolling at `speed`, nothing driving it, for 60 s: the speed and energy at the end.
inline void coastDown(Engine& e, bool fixed_masses, const char* engine_name) {
  for (double speed : {1.0, 2.0, 3.0, 5.0}) {
    e.reset(fixed_masses);
    e.setTargets({0, 0, 0});
    e.setRolling(speed);
    StepState s = e.step();
    const double e0 = s.energy;
    const double dt = e.dt();
    const int steps = static_cast<int>(std::lround(60.0 / dt));
    double slip_energy = 0.0;
    for (int k = 1; k < steps; ++k) {
      s = e.step();
      slip_energy += s.slip_power * dt;
    }
    std::printf("RESULT|%s|coast_%s|v0=%g|speed_60s=%.5f|energy_change_J=%.5f|slip_loss_J=%.5f\n", engine_name,
                fixed_masses ? "fixed" : "servo", speed, speedOf(s.velocity), s.energy - e0, slip_energy);
  }
}

// (c) the open-loop drive of scenes/sphere_sine.yaml (y_i = 0.8 sin(2 pi f_i t + phi_i), f = 0.25, 0.15, 0.2 Hz,
// phi = 0, 1, 2 rad, targets y_i x 0.15 m at 50 Hz) for 600 s, at `phases` sets of phases phi_i + k d_i.
inline void sineDrive(Engine& e, int phases, const char* engine_name) {
  const double f[3] = {0.25, 0.15, 0.2}, phi0[3] = {0.0, 1.0, 2.0}, d[3] = {0.9, 1.7, 2.3};
  for (int k = 0; k < phases; ++k) {
    e.reset(false);
    const double dt = e.dt();
    const int steps = static_cast<int>(std::lround(600.0 / dt));
    const int control_interval = std::max(1, static_cast<int>(std::lround(kControlPeriod / dt)));
    double speed = 0, spin = 0, power = 0, slip_speed = 0;
    long slipping = 0, airborne = 0;
    for (int n = 0; n < steps; ++n) {
      if (n % control_interval == 0) {
        const double t = n * dt;
        std::array<double, 3> target{};
        for (int i = 0; i < 3; ++i) target[i] = 0.8 * std::sin(2 * M_PI * f[i] * t + phi0[i] + k * d[i]) * kTravel;
        e.setTargets(target);
      }
      const StepState s = e.step();
      speed += speedOf(s.velocity);
      spin += std::abs(s.omega[2]);
      power += s.slip_power;
      slip_speed += s.slip_speed;
      if (!s.touching) ++airborne;
      if (s.touching && s.slip_speed > kSlipThreshold) ++slipping;
    }
    std::printf(
        "RESULT|%s|sine|phase=%d|mean_speed=%.5f|mean_abs_omega_z=%.5f|slip_power_W=%.5f|"
        "mean_slip_speed=%.5f|slipping=%.5f|airborne=%.5f\n",
        engine_name, k, speed / steps, spin / steps, power / steps, slip_speed / steps,
        static_cast<double>(slipping) / steps, static_cast<double>(airborne) / steps);
  }
}

// The command line both programs share: [coast|sine|all] [phases]; false (after the usage on stderr) when wrong.
struct Selection {
  std::string what = "all";
  int phases = 8;
};

inline bool parseSelection(int argc, char** argv, const char* program, Selection& s) {
  if (argc > 1) s.what = argv[1];
  if (argc > 2) s.phases = std::atoi(argv[2]);
  if ((s.what == "coast" || s.what == "sine" || s.what == "all") && s.phases >= 1) return true;
  std::fprintf(stderr, "usage: %s [coast|sine|all] [phases >= 1]%s\n", program,
               std::string(program) == "gso_bench_ode_check" ? " [key=value ...]" : "");
  return false;
}

inline void runSelection(Engine& e, const Selection& s, const char* engine_name) {
  if (s.what != "sine") {
    coastDown(e, true, engine_name);
    coastDown(e, false, engine_name);
  }
  if (s.what != "coast") sineDrive(e, s.phases, engine_name);
}

}  // namespace ode_check
