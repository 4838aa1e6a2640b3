// A robot of robot_definition.h (the paper's Sphere and Barrel, or any other registered one) in Simbody: a
// shell on a translation and a ball joint with one to three internal masses on orthogonal sliders through its centre,
// servo-driven, on a flat ground (z = 0) with Coulomb friction and rolling friction.
//
// Stepping. Simbody supplies the multibody model and its O(n) operators (M, M^-1, J^T, N(q), the articulated-body
// inertias); the time stepping is fixed-step symplectic Euler written here, like ODE's, because the
// error-controlled integrators cost 5-100x more on this contact problem (docs/model.md §4; bench/ measures ours).
// physics.integrator selects its form:
//   momentum (default): drift q+ = q + dt N(q) u; carry the momentum to q+; servo and forces at q+; kick
//     M(q+) u* = p + dt (f + g); then the impulses at q+. While the shell's centre rests, its angular momentum is
//     exchanged with the masses exactly; no step is split;
//   velocity: servo from q, u; u* = u + h M^-1 (f - c(q, u)); impulses; q += h N(q) u+, with fast spins split
//     into substeps of h.
// The impulses (impulse_solver.h) are the normal contacts (an implicit spring-damper: a compliant constraint),
// tangential friction at the contact points and the sliders' stops: no slip unless the friction cone is
// exceeded, and a slider never passes its stop.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/rng.h"
#include "physics/params.h"
#include "physics/robot_definition.h"
#include "physics/servo.h"

namespace gso::physics {

// What the last physics step's contact with the ground did, summed over its points (world frame, SI units).
struct ContactObservation {
  int points = 0;                          // points touching the ground
  double normal_force = 0.0;               // [N]
  std::array<double, 2> friction_force{};  // [N] tangential force on the shell, world x and y
  double slip_speed = 0.0;                 // [m/s] the fastest touching material point's tangential speed
  double slip_power = 0.0;                 // [W] taken out by friction: -F_t . v_t summed over the points
  bool sliding = false;                    // a point's friction is at its Coulomb bound
  double max_depth = 0.0;                  // [m] the deepest touching point's compression at the step's start
  // The step's impulse solves (contacts, friction, stops): their sweeps summed, and whether every one converged
  // (impulse_solver.h); 0 and true for a step with nothing to solve.
  int solver_sweeps = 0;
  bool solver_converged = true;
  bool operator==(const ContactObservation& o) const;
};

// What the rest of the program may know about the robot after a step: world frame, SI units.
struct Observation {
  double time = 0.0;                   // [s]
  std::array<double, 3> position{};    // shell centre [m]
  std::array<double, 4> quaternion{};  // body to world (w, x, y, z)
  std::array<double, 3> velocity{};    // shell centre [m/s]
  std::array<double, 3> omega{};       // shell angular velocity [rad/s]
  // [m] each slider's position as the original measured it: the shell's centre minus the mass, along the slider's
  // body axis (ODE's slider position with the shell as body 1). Unused entries 0.
  std::array<double, kMaxSliders> sliders{};
  double kinetic_energy = 0.0;    // [J]
  double potential_energy = 0.0;  // [J] gravity (relative to z = 0) and contact springs
  ContactObservation contact;     // of the last physics step
  double energy() const { return kinetic_energy + potential_energy; }
};

// Everything a robot's next step depends on besides its model (definition and parameters) and the motors given:
// a value, copied, compared and written whole. Robot::state() takes it and Robot::restore() puts it back, so a run
// can be checkpointed and branched; the steps after a restore are those after the state was taken, to the bit.
struct RobotState {
  static constexpr const char* kFormat = "gso-robot-state-2";
  std::string robot;               // the definition's type, checked by restore()
  std::vector<double> q, u;        // Simbody's generalized coordinates and speeds (the shell, then the sliders)
  std::vector<ServoState> servos;  // one per slider
  std::array<double, kMaxSliders> targets{};      // [m] the servo targets the motors set
  std::array<double, kMaxSliders> servo_force{};  // [N] held over the step
  // The momentum scheme's generalized momentum p = M u the last step left (to the bit: M u of the speeds differs
  // by round-off), when `momentum_valid`.
  std::vector<double> momentum;
  bool momentum_valid = false;
  ContactObservation contact;  // the last step's contact (its `sliding` shapes the next step's predictor)
  long long step_count = 0;    // time = step_count x physics.dt

  bool operator==(const RobotState& o) const;
  bool operator!=(const RobotState& o) const { return !(*this == o); }
  std::string toBytes() const;  // core/state_io.h's form
  // Throws UserError naming `what` for bytes that are not a robot state of this format.
  static RobotState fromBytes(std::string_view bytes, const std::string& what);
};

// A robot's model: its definition, its parameters and its Simbody system, built once and never changed after. Robots
// of one model share it, each stepping its own state (RobotState and Simbody's caches): a copy of a robot is a Robot
// of its model() restored to its state(), without building the model again. One thread at a time: Simbody's System
// keeps mutable realisation statistics, so robots of one model must not step concurrently.
class RobotModel {
 public:
  // Builds the model of the robot `robot.type` names (robot_definition.h). Throws UserError for an unknown type or
  // inconsistent parameters, and where the step's assumptions do not hold (defineRobot's checks).
  static std::shared_ptr<const RobotModel> build(const RobotParams& robot, const PhysicsParams& physics);
  ~RobotModel();
  RobotModel(const RobotModel&) = delete;
  RobotModel& operator=(const RobotModel&) = delete;

  const RobotDefinition& definition() const;
  const RobotParams& robotParams() const;
  const PhysicsParams& physicsParams() const;

 private:
  RobotModel();
  friend class Robot;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class Robot {
 public:
  // Builds the robot `robot.type` names and its model (RobotModel::build, whose errors it throws). `rng` is used
  // only for random initial conditions.
  Robot(const RobotParams& robot, const PhysicsParams& physics, Rng& rng);
  // A robot of `model` at the model's initial conditions.
  Robot(std::shared_ptr<const RobotModel> model, Rng& rng);
  ~Robot();
  Robot(const Robot&) = delete;
  Robot& operator=(const Robot&) = delete;

  const std::shared_ptr<const RobotModel>& model() const;
  const RobotDefinition& definition() const;
  int numSensors() const;
  int numMotors() const;
  double dt() const;

  // Motor values y in [-1, 1] (clipped) set the servo targets: slider i's coordinate, counted as
  // robot.slider_sign says, driven to y_i * range * diameter. With the original's sign a positive y_i puts mass i
  // at -y_i * range * diameter along body axis i.
  void setMotors(const double* y);
  // One physics step. Throws SimulationError if the state becomes non-finite or the energy runs away.
  void step();

  // The paper's sensors: the world z-component of each body axis (x, y, z for the Sphere; x, y for the Barrel).
  void sensors(double* x) const;
  Observation observe() const;
  // What the last physics step's contact did (observe().contact, without the rest of the observation).
  const ContactObservation& contact() const;

  RobotState state() const;
  // Puts the robot into `s` (taken from this robot or one of the same model). Throws UserError for a state of
  // another robot type or shape (check()); the robot is unchanged then.
  void restore(const RobotState& s);
  // Throws what restore() would for `s`, changing nothing.
  void check(const RobotState& s) const;

 private:
  friend class RobotProbe;  // robot_probe.h
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gso::physics
