// Parameters of the robots and of the physics, as plain structs (SI units, radians), with their defaults: the
// one place a default is written (src/scene/scene_params.cpp registers every field with unit, range and
// description and never repeats a value). Defaults are the values of the authors' April-2007 experiment code
// unless a comment says otherwise; every choice that the paper leaves open, or where paper and code disagree,
// is a field here and a key in the scene file (docs/model.md says where each value comes from).
// Standard library only: the scene module binds these fields without seeing Simbody.
#pragma once

#include <string>
#include <vector>

namespace gso::physics {

// The servo that drives each internal mass toward its target (docs/model.md §2). Each law is written in
// continuous time with SI constants, so that it is the same device at any physics step; the original
// per-step constants are converted at their reference step of 0.01 s. e = target - position [m], v the
// slider speed [m/s], I the integral state [m]:
enum class ServoVariant {
  Pid2006,       // dI/dt = (ki e - I) / integral_time;  F = kp (e + I - kd v), not clipped.
  Pid2007April,  // dI/dt = (ki e - I) / integral_time;  F = clip(kp (e + I + kd de/dt), +-max_force).
  Pid2007July,   // dI/dt = ki_rate e, I clipped to +-0.5 m;  D = clip(kd de/dt, +-0.9 m);
                 // F = clip(kp (e + I + D), +-max_force).
};

// How the servo's integral takes the error over a physics step (docs/model.md §2, "The integral over the step").
enum class IntegralRule {
  // The error linear over the step, from the last position to this one under this step's target (the target is
  // held between control steps): exact for it, second order in the step.
  Linear,
  // The error held at the step's end value over the step: the original's per-step law at dt 0.01, first order.
  Held,
};

struct ServoParams {
  ServoVariant variant = ServoVariant::Pid2007April;
  double kp = 150.0;         // [N/m] proportional gain (pendular mass 1 kg x motorpowerfactor 150)
  double max_force = 150.0;  // [N] force clip of the 2007 laws (the original clipped at KP x 1 m)
  // Static gain of the leaky integral (Pid2006, Pid2007April) [1]; the integral's rate for Pid2007July
  // [1/s] (the July code's KI). The original's KI = 1.
  double ki = 1.0;
  // [s] time constant of the leaky integral (Pid2006, Pid2007April). The original leaked by a factor
  // 0.05 per 0.01-s step: tau = -0.01 s / ln(0.95) = 0.19496 s, so that exp(-0.01 / tau) = 0.95.
  double integral_time = 0.19495725746223672;
  IntegralRule integral_rule = IntegralRule::Linear;
  // [s] derivative time: D = kd de/dt (2007 laws), D = -kd v (Pid2006). The April code's KD = 10 per
  // 0.01-s step is 0.1 s: a damper of kp kd = 15 N s/m at any step.
  double kd = 0.1;
  // [s] The 2007 laws differentiate the error, so a new target kicks the mass: at the original step the kick
  // was KD times the target's jump for one 0.01-s step, clipped at max_force. The derivative sees a target
  // jump as a ramp over kick_time, so that the kick has the same force and duration at any physics step (a
  // jump within one step would give a force ~ 1/dt, clipped ever harder as dt shrinks). 0.01 s: the original
  // per-step kick at dt 0.01, to the bit; 0: the jump within one step at any dt.
  double kick_time = 0.01;
  bool enabled = true;
};

enum class ShellInertia {
  Solid,  // a solid body's inertia, as ODE's dMassSetSphere / dMassSetCylinder gave the original
  Thin,   // a thin shell (a sphere's surface; a cylinder's mantle), closer to a real shell
};

// Which way a positive motor value moves a mass (docs/model.md §1, "Which way a positive motor moves a mass"). The
// servo drives the slider coordinate s_i to y_i * range * diameter; the key says how s_i is counted along body
// axis i.
enum class SliderSign {
  // s_i = (shell centre - mass) . a_i, as the original measured it: its slider joints joined the shell (ODE's body
  // 1) to the mass (body 2), and ODE counts a slider as (body 1 - body 2) . axis. A positive motor puts mass i at
  // -y_i * range * diameter, on the negative side of its axis.
  ShellMinusMass,
  // s_i = (mass - shell centre) . a_i: the mirrored robot, a positive motor puts the mass on the positive side.
  MassMinusShell,
};

enum class InitialOrientation {
  Identity,  // body axes on the robot's resting axes
  Random,    // drawn from the run's seed, as the robot defines it (robot_definition.h)
};

struct RobotParams {
  // The name of a registered robot (robot_definition.h: "sphere", "barrel", ...).
  std::string type = "sphere";
  double diameter = 1.0;    // [m] shell diameter; the barrel's length equals its diameter
  double shell_mass = 0.3;  // [kg] (the barrel experiments used 1.0)
  ShellInertia shell_inertia = ShellInertia::Solid;
  double mass = 1.0;                // [kg] each internal (pendular) mass
  double mass_radius = 1.0 / 14.0;  // [m] radius of each internal mass (diameter/7 in the original)
  double range = 0.15;              // travel of each mass as a fraction of the diameter (paper text: 0.25)
  double stop_factor = 1.3;         // the joint stops sit at +-stop_factor*range*diameter
  SliderSign slider_sign = SliderSign::ShellMinusMass;
  ServoParams servo;
  InitialOrientation initial_orientation = InitialOrientation::Identity;
  std::vector<double> initial_position{0.0, 0.0};  // [m] x, y of the centre on the ground
};

enum class RollingAxes {
  Horizontal,  // rolling friction opposes w_x and w_y
  All,         // and w_z too
};

enum class NormalContact {
  // The spring-damper integrated implicitly, as a compliant constraint in the same impulse solve as friction
  // and the stops (ODE's ERP/CFM form): stable at any step and stiffness, and its impulse bounds the friction.
  Implicit,
  // The spring-damper's force at the start of the step, applied explicitly.
  Explicit,
  // The spring at the step's start depth, the damper implicit, as a compliant row of the same impulse solve:
  // symplectic Euler on the spring, so the step adds no damping of its own (the implicit row adds a damper of
  // stiffness x h). Stable while h sqrt(k / m) < 2 for the effective mass m at the point; needs damping > 0.
  SemiImplicit,
};

// How a step integrates the force-dependent slip's viscous law, the tangential force F = -v / slip inside the friction
// cone (docs/model.md §3, "The slip's rule").
enum class SlipRule {
  // The theta method on the slip velocity, v_theta = theta v+ + (1 - theta) v~ (v~ the velocity the step's kick starts
  // from) with theta = max(1/2, 1 - tau / h), tau = slip / W the slip's relaxation time on the point's effective mass
  // 1 / W: the trapezoidal rule, second order, where the step resolves the relaxation (h <= 2 tau), and up to
  // implicit Euler (theta -> 1, slip 0) where it does not, so that the slip velocity never changes sign from
  // the rule alone.
  Trapezoidal,
  // Implicit Euler, v+ = -slip F: ODE's row (dContactSlip as CFM). First order: at dt 0.01
  // the April-2007 Sphere's sine drive rolls 6.5 % slower and spins 4.7 % less than at dt 0.00125 (32 phases).
  Implicit,
};

enum class Integrator {
  // Semi-implicit Euler on the generalized momentum p = M(q) u, positions first (robot.cpp, momentumStep):
  //   q+ = q + h N(q) u,   u~ = M(q+)^-1 p~,   M(q+) u+ = p~ + h (f(q+, u~) + g(q+, u~)) + J^T lambda,
  // with p~ = M(q) u on the shell's speeds and M(q+) u on the sliders', and g the part of dM/dt u - c(q, u) not
  // taken by that transport (docs/model.md §4). Whenever the shell's centre is at rest, the angular momentum
  // about it is exchanged between shell and masses exactly.
  Momentum,
  // Semi-implicit Euler on the velocities: u+ = u + h M(q)^-1 (f - c(q, u)) + impulses, q+ = q + h N(q) u+
  // (ODE's form). Loses spin in proportion to the step when the masses move.
  Velocity,
};

struct ContactParams {
  NormalContact normal = NormalContact::Implicit;
  double stiffness = 2.0e4;  // [N/m] normal penalty spring per contact point
  double damping = 100.0;    // [N s/m] normal damper per contact point
  double friction = 1.6;     // Coulomb coefficient (April 2007: foam roughness 2 x plastic 0.8)
  // [m/(N s)] force-dependent slip, as ODE's dContactSlip1/2 in both tangential directions: inside the friction
  // cone the contact point slides at slip x the tangential force, a tangential damper of 1/slip N s/m. 0: no
  // slip inside the cone. April 2007: foam 0.1 + plastic 0.01 = 0.11.
  double slip = 0.0;
  SlipRule slip_rule = SlipRule::Trapezoidal;
  // [N m s] viscous torque -c_r w on the shell while it touches the ground. The 2007 code had none
  // (energy went into soft-contact slip); later lpzrobots scenes use tau = -0.1 w ("rolling friction").
  double rolling_friction = 0.1;
  RollingAxes rolling_axes = RollingAxes::Horizontal;
  double spin_damping = 0.0;            // [N m s] tau_z = -c w_z when |w_z| > threshold (code from Aug 2007: 0.1)
  double spin_damping_threshold = 0.2;  // [rad/s]
};

struct PhysicsParams {
  double dt = 0.01;                // [s] physics step
  long long control_interval = 2;  // physics steps per control step (original: 2, i.e. 50 Hz)
  double gravity = 9.81;           // [m/s^2] along -z
  double max_energy = 1.0e4;       // [J] a run whose mechanical energy exceeds this has diverged
  Integrator integrator = Integrator::Momentum;
  // [rad] integrator velocity only: a physics step is split so that no substep turns the shell more than this
  double max_rotation_per_step = 0.05;
  ContactParams contact;
};

}  // namespace gso::physics
