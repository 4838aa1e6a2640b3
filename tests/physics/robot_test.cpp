#include "physics/robot.h"
#include "physics/robot_probe.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include "core/error.h"

namespace gso::physics {
namespace {

struct Config {
  RobotParams robot;
  PhysicsParams physics;
};

double norm3(const std::array<double, 3>& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }

void run(Robot& r, double seconds, const std::vector<double>& y) {
  r.setMotors(y.data());
  const int steps = static_cast<int>(std::lround(seconds / r.dt()));
  for (int k = 0; k < steps; ++k) r.step();
}

TEST(Sphere, AtRestStaysAtRest) {
  Config s;
  Rng rng(1);
  Robot r(s.robot, s.physics, rng);
  run(r, 10.0, {0, 0, 0});
  const Observation o = r.observe();
  const double sink = 3.3 * 9.81 / s.physics.contact.stiffness;
  // It starts in static equilibrium; nothing drives it, so only round-off moves it.
  EXPECT_NEAR(o.position[2], 0.5 - sink, 1e-9);
  EXPECT_NEAR(o.position[0], 0.0, 1e-9);
  EXPECT_NEAR(o.position[1], 0.0, 1e-9);
  EXPECT_LT(norm3(o.velocity), 1e-9);
  double x[3];
  r.sensors(x);
  EXPECT_NEAR(x[0], 0.0, 1e-12);
  EXPECT_NEAR(x[1], 0.0, 1e-12);
  EXPECT_NEAR(x[2], 1.0, 1e-12);
}

TEST(Sphere, OneMassHeldAtItsLimitRollsAQuarterTurn) {
  Config s;
  Rng rng(1);
  Robot r(s.robot, s.physics, rng);
  run(r, 150.0, {1, 0, 0});
  const Observation o = r.observe();
  double x[3];
  r.sensors(x);
  // The displaced mass (at -travel along body x: the original's sign) ends straight below the centre: body x points
  // up. The servo holds the mass off-centre only along the axis, so the equilibrium is exact; 1e-3 allows the last
  // of the rocking.
  EXPECT_NEAR(x[0], 1.0, 1e-3);
  EXPECT_NEAR(x[2], 0.0, 3e-2);
  // Rolled a quarter of the circumference, pi/2 * R, without slip: within 1 % (the residual rocking).
  const double distance = std::hypot(o.position[0], o.position[1]);
  EXPECT_NEAR(distance, M_PI / 2 * 0.5, 0.01 * M_PI / 2 * 0.5);
  // And it has come to rest: it rocks like a pendulum (omega_n ~ 1.4 rad/s) that rolling friction damps
  // with a time constant of ~20 s, so 150 s leave e^-7 of the first swing.
  EXPECT_LT(norm3(o.velocity), 1e-3);
  EXPECT_LT(norm3(o.omega), 2e-3);
}

// The servo is a continuous-time device: a mass held at a constant command settles at the same position at any
// physics step, without the rattle against its stop that a per-step derivative gave at dt <= 0.002.
TEST(Sphere, AHeldMassSitsAtTheSamePositionAtAnyStep) {
  double reference = 0.0;
  for (double dt : {0.01, 0.005, 0.0025, 0.001}) {
    Config s;
    s.physics.dt = dt;
    Rng rng(1);
    Robot r(s.robot, s.physics, rng);
    run(r, 50.0, {0.5, 0, 0});
    double lo = 1e9, hi = -1e9, sum = 0.0;
    const int steps = static_cast<int>(std::lround(10.0 / dt));
    for (int k = 0; k < steps; ++k) {
      r.step();
      const double q = r.observe().sliders[0];
      lo = std::min(lo, q);
      hi = std::max(hi, q);
      sum += q;
    }
    const double mean = sum / steps;
    if (dt == 0.01) reference = mean;
    // 1e-4 m between steps (measured: 4e-6); the sag below the 0.075-m target is the static stiffness
    // kp (1 + ki) = 300 N/m against the mass's weight along the tilted slider.
    EXPECT_NEAR(mean, reference, 1e-4) << "dt " << dt;
    EXPECT_GT(mean, 0.05) << "dt " << dt;
    // No rattle: over the last 10 s the mass moves by less than 1 mm (measured 2.2e-4 m, the shell's last
    // rocking); the per-step servo swung it over 0.19 m, between its target and its stop.
    EXPECT_LT(hi - lo, 1e-3) << "dt " << dt;
  }
}

// The linearised model of the Sphere rocking about a mass held at its target along the body x axis, which
// points down (docs/model.md §2, §5). The shell rolls without slip about the world y axis by theta; the mass on
// body z (horizontal at equilibrium, in the plane of the rocking) slides by s against its servo; the held mass
// sits at a = travel + m g / (kp (1 + ki)), below the centre; the mass on body y stays on the axis. To second
// order, with J the inertia about the contact point of everything turning with the shell:
//   J theta'' - m R s'' = -m g (a theta + s),        m s'' - m R theta'' = -m g theta + F,
//   F = kp (-s + I - kd s'),   I' = (-ki s - I) / integral_time          (the April servo, target 0).
// Returns the period 2 pi / Im(lambda) of the slowest oscillating eigenvalue of this 5-state system.
double linearRockingPeriod(const RobotDefinition& d, const ServoParams& servo, double g) {
  const double m = d.mass, R = d.radius;
  const double a = d.travel + m * g / (servo.kp * (1 + servo.ki));
  const double shell = d.shell_mass * d.shell_unit_inertia[1];
  const double mass_spin = d.mass * 0.4 * d.mass_radius * d.mass_radius;  // each mass turns with the shell
  const double J = d.shell_mass * R * R + shell + 3 * mass_spin + m * (R - a) * (R - a) + 2 * m * R * R;
  Eigen::Matrix2d M, K;
  M << J, -m * R, -m * R, m;
  K << m * g * a, m * g, m * g, 0;
  // State (theta, s, theta', s', I).
  Eigen::Matrix<double, 2, 5> F = Eigen::Matrix<double, 2, 5>::Zero();
  F.leftCols<2>() = -K;
  F(1, 1) -= servo.kp;
  F(1, 3) -= servo.kp * servo.kd;
  F(1, 4) += servo.kp;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(5, 5);
  A(0, 2) = A(1, 3) = 1;
  A.middleRows(2, 2) = M.inverse() * F;
  A(4, 1) = -servo.ki / servo.integral_time;
  A(4, 4) = -1 / servo.integral_time;
  double slowest = 0;
  const Eigen::VectorXcd eigenvalues = Eigen::EigenSolver<Eigen::MatrixXd>(A).eigenvalues();
  for (const std::complex<double>& lambda : eigenvalues) {
    if (std::abs(lambda.imag()) > 1e-9 && (slowest == 0 || std::abs(lambda.imag()) < slowest)) {
      slowest = std::abs(lambda.imag());
    }
  }
  return 2 * M_PI / slowest;
}

// The small rocking with one mass held at its limit and rolling friction 0 has the linearised model's period
// (4.4976 s at the defaults) within 1 %, at the reference step and a finer one; measured 4.4970 s at dt 0.01 and
// 4.4975 s at 0.0025 over five periods. The servo is part of the model: with the sliding mass locked the period
// would be 3.96 s.
TEST(Sphere, SmallRockingHasTheLinearisedPeriod) {
  Config s;
  s.physics.contact.rolling_friction = 0.0;
  const double predicted = [&] {
    Rng rng(1);
    Robot r(s.robot, s.physics, rng);
    return linearRockingPeriod(r.definition(), r.definition().servo, s.physics.gravity);
  }();
  EXPECT_NEAR(predicted, 4.50, 0.01);
  for (double dt : {0.01, 0.0025}) {
    s.physics.dt = dt;
    Rng rng(1);
    Robot r(s.robot, s.physics, rng);
    // Body x straight up and the mass held at -travel along it (y = +1, the original's sign), below the centre at
    // its equilibrium: a quarter turn about the world y axis.
    RobotProbe(r).setShellOrientation({std::sqrt(0.5), 0, -std::sqrt(0.5), 0});
    const RobotDefinition& d = r.definition();
    RobotProbe(r).setSliders({d.travel + d.mass * s.physics.gravity / (d.servo.kp * (1 + d.servo.ki)), 0, 0},
                             {0, 0, 0});
    run(r, 5.0, {1, 0, 0});  // the servo's integral charges; nothing rocks yet
    const double w0 = 0.02;  // [rad/s] about 0.014 rad of rocking
    RobotProbe(r).setShellVelocity({w0 * d.radius, 0, 0}, {0, w0, 0});
    std::vector<double> crossings;
    double last = r.observe().velocity[0], t_last = r.observe().time;
    const int steps = static_cast<int>(std::lround(30.0 / dt));
    for (int k = 0; k < steps; ++k) {
      r.step();
      const Observation o = r.observe();
      if (last < 0 && o.velocity[0] >= 0) {
        crossings.push_back(t_last + (o.time - t_last) * (-last) / (o.velocity[0] - last));
      }
      last = o.velocity[0];
      t_last = o.time;
    }
    ASSERT_GE(crossings.size(), 5u) << "dt " << dt;
    const double period = (crossings.back() - crossings.front()) / (crossings.size() - 1);
    EXPECT_NEAR(period, predicted, 0.01 * predicted) << "dt " << dt;
  }
}

// Nothing in the model resists a spin about the vertical (a point contact has no torsional friction; rolling
// friction opposes w_x and w_y only), and the numerics add no drag: a Sphere spinning in place with its masses
// held keeps its rate at every step. Measured: 2 and 10 rad/s unchanged to 1e-4 after 60 s at dt 0.01,
// 0.005, 0.0025 (bound 1e-3 relative).
TEST(Sphere, ASteadySpinKeepsItsRateAtAnyStep) {
  for (double dt : {0.01, 0.005, 0.0025}) {
    for (double w : {2.0, 10.0}) {
      Config s;
      s.physics.dt = dt;
      Rng rng(1);
      Robot r(s.robot, s.physics, rng);
      run(r, 5.0, {0, 0, 0});  // the masses settle at their sag
      RobotProbe(r).setShellVelocity({0, 0, 0}, {0, 0, w});
      run(r, 60.0, {0, 0, 0});
      const Observation o = r.observe();
      EXPECT_NEAR(o.omega[2], w, 1e-3 * w) << "dt " << dt << ", w " << w;
      EXPECT_LT(std::hypot(o.omega[0], o.omega[1]), 1e-3) << "dt " << dt << ", w " << w;
    }
  }
}

// The spin 2 s after a 3 rad/s spin is set on the Sphere whose masses circle on their sliders (two sinusoids in
// quadrature at 0.5 Hz, 0.8 of the range): the masses and the shell exchange angular momentum all the time.
double spinWithCirclingMasses(Integrator integrator, double dt) {
  Config s;
  s.physics.integrator = integrator;
  s.physics.dt = dt;
  Rng rng(1);
  Robot r(s.robot, s.physics, rng);
  run(r, 5.0, {0.6, -0.4, 0.3});
  RobotProbe(r).setShellVelocity({0, 0, 0}, {0, 0, 3.0});
  const int steps = static_cast<int>(std::lround(2.0 / dt));
  for (int k = 1; k <= steps; ++k) {
    const double t = k * dt;
    const double y[3] = {0.8 * std::sin(M_PI * t), 0.8 * std::cos(M_PI * t), 0.3};
    r.setMotors(y);
    r.step();
  }
  return r.observe().omega[2];
}

TEST(Sphere, TheSpinExchangedWithMovingMassesIsTheSameAtAnyStep) {
  // The momentum integrator keeps the angular momentum about the centre of mass exactly over each drift and turns
  // the shell at the step's mean angular velocity (robot.cpp, momentumStep). Measured w_z after 2 s: 3.870 rad/s
  // at dt 0.01 and 0.005, 3.872 at 0.0025, 3.874 at 0.001 (0.1 %; the drift at the start's angular velocity gave
  // 3.948, 3.912 and 3.883 at dt 0.01, 0.005, 0.001). The velocity integrator loses spin in proportion to dt:
  // 3.609, 3.715 and 3.841 (6 %). Tolerance 2.5 %.
  const double fine = spinWithCirclingMasses(Integrator::Momentum, 0.001);
  EXPECT_NEAR(spinWithCirclingMasses(Integrator::Momentum, 0.01), fine, 0.025 * fine);
  EXPECT_NEAR(spinWithCirclingMasses(Integrator::Momentum, 0.005), fine, 0.0125 * fine);
  const double velocity_fine = spinWithCirclingMasses(Integrator::Velocity, 0.001);
  EXPECT_LT(spinWithCirclingMasses(Integrator::Velocity, 0.01), 0.96 * velocity_fine)
      << "the test no longer shows the velocity integrator's loss of spin";
}

TEST(Sphere, RollsWithoutSlipOnHighFriction) {
  Config s;
  s.physics.contact.friction = 10.0;
  Rng rng(1);
  Robot r(s.robot, s.physics, rng);
  int rolling = 0, steps = 0;
  double max_slip = 0.0, travelled = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * 0.01;
    const double y[3] = {std::sin(2 * M_PI * 0.25 * t), std::sin(2 * M_PI * 0.25 * t + 2.0), 0.5 * std::sin(t)};
    r.setMotors(y);
    r.step();
    const Observation o = r.observe();
    // Velocity of the shell's material point at the bottom: v + w x (-R z).
    const std::array<double, 3> slip{o.velocity[0] - o.omega[1] * 0.5, o.velocity[1] + o.omega[0] * 0.5, 0.0};
    ++steps;
    if (norm3(o.velocity) > 0.05) {
      ++rolling;
      max_slip = std::max(max_slip, norm3(slip));
    }
    travelled += norm3(o.velocity) * 0.01;
  }
  EXPECT_GT(travelled, 2.0) << "the sine drive should make it roll";
  EXPECT_GT(rolling, steps / 2);
  // The friction impulse zeroes the bottom point's tangential velocity each step up to the solver's
  // tolerance (1e-12 N s on the impulses); 1e-9 m/s leaves room for round-off.
  EXPECT_LT(max_slip, 1e-9);
}

struct EnergyChange {
  double gain = 0.0;  // largest rise above the initial energy, relative to it
  double loss = 0.0;  // largest fall below it, relative
  double worst() const { return std::max(gain, loss); }
};

EnergyChange energyChange(double dt, double seconds, NormalContact contact, double press) {
  Config s;
  s.physics.dt = dt;
  s.physics.contact.friction = 0.0;
  s.physics.contact.damping = 0.0;
  s.physics.contact.rolling_friction = 0.0;
  s.physics.contact.normal = contact;
  // The servo without integral action and damping is a conservative spring toward the targets (0 here);
  // its potential energy 1/2 kp q^2 is added below.
  s.robot.servo.variant = ServoVariant::Pid2006;
  s.robot.servo.ki = 0.0;
  s.robot.servo.kd = 0.0;
  const double kp = s.robot.servo.kp;
  Rng rng(1);
  Robot r(s.robot, s.physics, rng);
  const double zero[3] = {0, 0, 0};
  r.setMotors(zero);
  // Pressed `press` below its resting depth (1.6 mm), tumbling slowly, masses off-centre: it oscillates on
  // the undamped contact spring without leaving the ground (the spring law stays smooth) while the masses
  // oscillate on their servo springs, without reaching the stops.
  const double sink = 3.3 * 9.81 / s.physics.contact.stiffness;
  RobotProbe(r).setShellPosition({0.0, 0.0, 0.5 - sink - press});
  RobotProbe(r).setShellVelocity({0.4, -0.2, 0.0}, {0.1, 0.05, 0.3});
  RobotProbe(r).setSliders({0.03, -0.02, 0.0}, {0.02, 0.0, 0.0});
  auto energy = [&](const Observation& o) {
    return o.energy() +
           0.5 * kp * (o.sliders[0] * o.sliders[0] + o.sliders[1] * o.sliders[1] + o.sliders[2] * o.sliders[2]);
  };
  const double e0 = energy(r.observe());
  EnergyChange change;
  const int steps = static_cast<int>(std::lround(seconds / dt));
  for (int k = 0; k < steps; ++k) {
    r.step();
    const Observation o = r.observe();
    for (int i = 0; i < 3; ++i) {
      // Beyond ~10 s the masses drift into the (inelastic) stops, which would end the conservative regime.
      EXPECT_LT(std::abs(o.sliders[i]), RobotProbe(r).stopPosition()) << "test left its regime";
    }
    change.gain = std::max(change.gain, (energy(o) - e0) / e0);
    change.loss = std::max(change.loss, (e0 - energy(o)) / e0);
  }
  return change;
}

TEST(Sphere, ConservesEnergyWithoutFrictionAndDampingExplicitContact) {
  // The explicit spring-damper with symplectic Euler keeps the energy error bounded (no drift) and shrinking
  // with dt. The initial energy is ~16 J, mostly potential; errors are relative to it. Measured (momentum
  // integrator): 0.44 % over 5 s and 0.62 % over 10 s at dt = 0.01 (bounded, not drifting), 0.032 % at
  // dt = 0.001; the velocity integrator gave 0.40 %, 0.43 % and 0.027 %. Bounds: up to twice those.
  const auto ex = NormalContact::Explicit;
  const double coarse = energyChange(0.01, 5.0, ex, 0.001).worst();
  const double coarse_long = energyChange(0.01, 10.0, ex, 0.001).worst();
  const double fine = energyChange(0.001, 5.0, ex, 0.001).worst();
  EXPECT_LT(coarse, 0.01);
  EXPECT_LT(coarse_long, 0.01);
  EXPECT_LT(fine, 0.001);
  EXPECT_LT(fine, coarse / 5) << "the error should shrink at least linearly with dt";
}

TEST(Sphere, NeverGainsEnergyWithoutFrictionAndDamping) {
  // The implicit contact (the default) is a compliant constraint integrated by implicit Euler: with its
  // damper off it still takes energy out of the contact's vibration, at a rate about proportional to dt, and
  // puts none in. From rest depth, 10 s, measured (momentum integrator): at dt 0.01 the largest loss 0.21 % and
  // the largest gain 0.16 % (the bounded error of symplectic Euler in the other modes, which the explicit
  // contact shows too, 0.4-0.6 %); at dt 0.001 a loss of 0.038 % and a gain of 1.2e-4, first order in dt like
  // the coarse one (the velocity integrator: 0.33 % and 0.16 %, 0.05 % and 7e-6). Bounds: gains 0.4 % and
  // 2.5e-4, losses 1 % and 0.2 %, and both shrink with dt.
  const auto im = NormalContact::Implicit;
  const EnergyChange coarse = energyChange(0.01, 10.0, im, 0.0);
  const EnergyChange fine = energyChange(0.001, 10.0, im, 0.0);
  EXPECT_LT(coarse.gain, 0.004);
  EXPECT_LT(fine.gain, 2.5e-4);
  EXPECT_LT(fine.gain, coarse.gain / 5) << "the bounded error should shrink with dt";
  EXPECT_LT(coarse.loss, 0.01);
  EXPECT_LT(fine.loss, 0.002);
  EXPECT_LT(fine.loss, coarse.loss / 3) << "the implicit contact's loss should shrink with dt";
}

TEST(Sphere, SlidersNeverPassTheirStops) {
  Config s;
  Rng rng(7);
  Robot r(s.robot, s.physics, rng);
  Rng commands(3);
  double worst = 0.0;
  int at_stop = 0;
  for (int k = 0; k < 6000; ++k) {
    if (k % 10 == 0) {
      // Full-scale random commands, flipped often: the masses slam into the stops.
      const double y[3] = {commands.uniform(-1, 1) > 0 ? 1.0 : -1.0, commands.uniform(-1, 1),
                           commands.uniform(-1, 1) > 0 ? 1.0 : -1.0};
      r.setMotors(y);
    }
    r.step();
    const Observation o = r.observe();
    for (int i = 0; i < 3; ++i) {
      worst = std::max(worst, std::abs(o.sliders[i]));
      if (std::abs(o.sliders[i]) > RobotProbe(r).stopPosition() - 1e-9) ++at_stop;
    }
  }
  EXPECT_GT(at_stop, 0) << "the test never drove a mass to its stop";
  // The stop impulse makes q_{k+1} land exactly on the stop; only round-off can pass it.
  EXPECT_LE(worst, RobotProbe(r).stopPosition() + 1e-12);
}

// A Barrel set rolling at 1 m/s with its masses commanded to the centre and no rolling friction.
double rollingBarrel(double dt, double ki, double seconds, double* worst_slip, double* highest, double* vz_rms) {
  Config s;
  s.robot.type = "barrel";
  s.robot.shell_mass = 1.0;
  s.robot.servo.ki = ki;
  s.physics.dt = dt;
  s.physics.contact.rolling_friction = 0.0;
  Rng rng(1);
  Robot r(s.robot, s.physics, rng);
  const double radius = 0.5, v = 1.0;
  // Lying with its axis along world -y: rolling towards +x turns it about +y at v / R.
  RobotProbe(r).setShellVelocity({v, 0.0, 0.0}, {0.0, v / radius, 0.0});
  const double zero[2] = {0, 0};
  r.setMotors(zero);
  *worst_slip = *highest = 0.0;
  double vz2 = 0.0;
  const int steps = static_cast<int>(std::lround(seconds / dt));
  for (int k = 0; k < steps; ++k) {
    r.step();
    const Observation o = r.observe();
    // The rim points' velocity v + w x r, r = (0, +-L, -R): its horizontal part is the slip.
    for (double l : {0.5, -0.5}) {
      const double sx = o.velocity[0] - o.omega[1] * radius - o.omega[2] * l;
      const double sy = o.velocity[1] + o.omega[0] * radius;
      *worst_slip = std::max(*worst_slip, std::hypot(sx, sy));
    }
    *highest = std::max(*highest, o.position[2]);
    vz2 += o.velocity[2] * o.velocity[2];
  }
  *vz_rms = std::sqrt(vz2 / steps);
  return r.observe().velocity[0];
}

// The rims neither slip nor leave the ground, at either step (the explicit contact bounced at dt 0.01:
// v_z rms 0.077 m/s, a rim up in 10 % of samples).
TEST(Barrel, RollsWithoutSlipOrBouncing) {
  for (double dt : {0.01, 0.005}) {
    double slip = 0, highest = 0, vz_rms = 0;
    rollingBarrel(dt, 1.0, 10.0, &slip, &highest, &vz_rms);
    // 1 mm/s (measured below 1e-9); the centre stays below R, so both rims keep touching (it rests 0.7 mm
    // into the ground); v_z rms below 1 mm/s.
    EXPECT_LT(slip, 1e-3) << "dt " << dt;
    EXPECT_LT(highest, 0.5) << "dt " << dt;
    EXPECT_LT(vz_rms, 1e-3) << "dt " << dt;
  }
}

// The April servo's leaky integral lags the masses' weight, which turns in the body frame at the roll rate,
// and so feeds energy into the rolling (docs/model.md §2): set rolling at 1 m/s with nothing to drive it, the
// Barrel speeds up (measured 1.13 m/s after 10 s). Without the integral the servo is a damped spring and
// takes energy out (0.47 m/s). This is the law's, not the numerics': it is the same at dt 0.005.
TEST(Barrel, TheServosLeakyIntegralFeedsEnergyIntoRolling) {
  double slip = 0, highest = 0, vz_rms = 0;
  for (double dt : {0.01, 0.005}) {
    EXPECT_GT(rollingBarrel(dt, 1.0, 10.0, &slip, &highest, &vz_rms), 1.05) << "dt " << dt;
    EXPECT_LT(rollingBarrel(dt, 0.0, 10.0, &slip, &highest, &vz_rms), 0.95) << "dt " << dt;
  }
}

// The Barrel rolling at 1 m/s with the April servo, at dt 0.01 against 0.001. The momentum integrator carries
// each slider's momentum m_i (qdot_i + a_i . v) to the new configuration as M(q+) u, which takes its coupling to
// the rolling shell exactly over the turn of the slider's axis. Measured after 10 s: 1.129, 1.134 and 1.139 m/s
// at dt 0.01, 0.005 and 0.001 (the velocity integrator: 1.138-1.140); a version that carried it as M(q) u plus
// dt times the coupling's rate gave 0.953 at dt 0.01. Tolerance 2.5 %.
TEST(Barrel, RollsAtTheSameSpeedAtAnyStep) {
  double slip = 0, highest = 0, vz_rms = 0;
  const double fine = rollingBarrel(0.001, 1.0, 10.0, &slip, &highest, &vz_rms);
  EXPECT_NEAR(rollingBarrel(0.01, 1.0, 10.0, &slip, &highest, &vz_rms), fine, 0.025 * fine);
}

TEST(Barrel, RollsAboutItsAxisWhichStaysHorizontal) {
  Config s;
  s.robot.type = "barrel";
  s.robot.shell_mass = 1.0;
  Rng rng(1);
  Robot r(s.robot, s.physics, rng);
  EXPECT_EQ(r.numSensors(), 2);
  double worst_tilt = 0.0, worst_off_axis = 0.0, travelled = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * 0.01;
    // A rotating centre of mass: the two masses trace a circle, which rolls the barrel.
    const double y[2] = {std::cos(2 * M_PI * 0.3 * t), std::sin(2 * M_PI * 0.3 * t)};
    r.setMotors(y);
    r.step();
    const Observation o = r.observe();
    // Body z (the cylinder axis) in world: third column of R(q).
    const double w = o.quaternion[0], x = o.quaternion[1], y_ = o.quaternion[2], z = o.quaternion[3];
    const std::array<double, 3> axis{2 * (x * z + w * y_), 2 * (y_ * z - w * x), 1 - 2 * (x * x + y_ * y_)};
    worst_tilt = std::max(worst_tilt, std::abs(axis[2]));
    const double wn = norm3(o.omega);
    if (wn > 0.5) {
      const double along = std::abs(axis[0] * o.omega[0] + axis[1] * o.omega[1] + axis[2] * o.omega[2]) / wn;
      worst_off_axis = std::max(worst_off_axis, 1.0 - along);
    }
    travelled += norm3(o.velocity) * 0.01;
  }
  EXPECT_GT(travelled, 3.0);
  // Both rims stay on the ground; the axis tilts only by the difference of their spring compressions.
  EXPECT_LT(worst_tilt, 1e-3);
  EXPECT_LT(worst_off_axis, 1e-3);
}

TEST(Robot, SameSeedSameTrajectory) {
  Config s;
  s.robot.initial_orientation = InitialOrientation::Random;
  std::vector<double> a, b;
  for (auto* out : {&a, &b}) {
    Rng rng(42);
    Robot r(s.robot, s.physics, rng);
    for (int k = 0; k < 500; ++k) {
      const double y[3] = {std::sin(k * 0.02), std::cos(k * 0.03), 0.3};
      r.setMotors(y);
      r.step();
      const Observation o = r.observe();
      out->insert(out->end(), o.position.begin(), o.position.end());
      out->insert(out->end(), o.quaternion.begin(), o.quaternion.end());
    }
  }
  EXPECT_EQ(a, b);  // bit for bit
}

TEST(Robot, RefusesStopsOutsideTheShell) {
  Config s;
  s.robot.range = 0.45;
  Rng rng(1);
  try {
    Robot r(s.robot, s.physics, rng);
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.range"), std::string::npos);
  }
}

}  // namespace
}  // namespace gso::physics

namespace gso::physics {
namespace {

double spinEnergyGain(Integrator integrator, double max_rotation_per_step) {
  Config s;
  s.physics.integrator = integrator;
  s.physics.max_rotation_per_step = max_rotation_per_step;
  Rng rng(1);
  Robot r(s.robot, s.physics, rng);
  // A pirouette: 40 rad/s about the vertical, all masses pressed against their stops by the servos (each at -0.19 m
  // along its axis: shell minus mass 0.19 m, driven towards -travel by y = +1).
  RobotProbe(r).setSliders({0.19, 0.19, 0.19}, {0, 0, 0});
  RobotProbe(r).setShellVelocity({0, 0, 0}, {0.3, -0.2, 40.0});
  const double e0 = r.observe().energy();
  double worst = 0;
  const double y[3] = {1, 1, 1};
  r.setMotors(y);
  for (int k = 0; k < 500; ++k) {
    r.step();
    worst = std::max(worst, r.observe().energy() - e0);
  }
  return worst / e0;
}

TEST(Sphere, AFastPirouetteGainsNoEnergy) {
  // Nothing drives the spin; contact, stops and servo can only take energy out. At 40 rad/s the shell
  // turns 0.4 rad per 0.01-s step. The momentum integrator (the default) takes the step whole and gains
  // 0.09 % at most (measured; the spin is still 36 rad/s after 5 s, 33 at dt 0.001). The velocity integrator
  // pumps energy in unsplit (measured: +93 % in 5 s), and split at 0.05 rad per substep it does not (0).
  EXPECT_LT(spinEnergyGain(Integrator::Momentum, 10.0), 0.01);  // the split does not apply to it
  EXPECT_LT(spinEnergyGain(Integrator::Velocity, 0.05), 0.01);
  EXPECT_GT(spinEnergyGain(Integrator::Velocity, 10.0), 0.05)
      << "the test no longer exercises the instability the split guards against";
}

}  // namespace
}  // namespace gso::physics

namespace gso::physics {
namespace {

// The April-2007 contact's values (physics.contact.preset ode_foam_2007_04, src/scene/scene_params.cpp): soft foam
// on plastic with force-dependent slip, no rolling friction; the normal row ODE's, the slip's rule the default
// (trapezoidal, where the preset sets ODE's implicit one).
Config foamContact(double dt) {
  Config s;
  s.physics.dt = dt;
  s.physics.contact.stiffness = 100.0 * 0.1 * 2.0 / 2.1 / 0.01;
  s.physics.contact.damping = 10.0 * 2.05 / 2.1;
  s.physics.contact.friction = 1.6;
  s.physics.contact.slip = 0.11;
  s.physics.contact.rolling_friction = 0.0;
  return s;
}

// One physics step of the sine drive of scenes/sphere_sine.yaml at time t, its targets set every step.
void sineDriveStep(Robot& r, double t) {
  const double y[3] = {0.8 * std::sin(2 * M_PI * 0.25 * t), 0.8 * std::sin(2 * M_PI * 0.15 * t + 1),
                       0.8 * std::sin(2 * M_PI * 0.2 * t + 2)};
  r.setMotors(y);
  r.step();
}

// Inside the friction cone the contact point slides at slip x the tangential force (ODE's force-dependent slip,
// docs/model.md §3), and the friction takes out slip x |F_t|^2, at any step. Checked at every physics step of a
// sine drive in which the force is not at its Coulomb bound and exceeds 0.05 N: to 1 % (measured: 1e-9).
TEST(Sphere, SlipsAtSlipTimesTheTangentialForce) {
  for (double dt : {0.01, 0.005, 0.0025}) {
    const Config s = foamContact(dt);
    Rng rng(1);
    Robot r(s.robot, s.physics, rng);
    int checked = 0;
    const int steps = static_cast<int>(std::lround(20.0 / dt));
    for (int k = 0; k < steps; ++k) {
      const double t = k * dt;
      sineDriveStep(r, t);
      const ContactObservation c = r.observe().contact;
      ASSERT_EQ(c.points, 1) << "dt " << dt << ", t " << t;
      const double force = std::hypot(c.friction_force[0], c.friction_force[1]);
      if (c.sliding || force < 0.05) continue;
      ++checked;
      ASSERT_NEAR(c.slip_speed, 0.11 * force, 0.01 * 0.11 * force) << "dt " << dt << ", t " << t;
      ASSERT_NEAR(c.slip_power, 0.11 * force * force, 0.01 * 0.11 * force * force) << "dt " << dt << ", t " << t;
    }
    EXPECT_GT(checked, steps / 2) << "dt " << dt;
  }
}

// The slip's viscous law is integrated to second order in the step (physics.contact.slip_rule trapezoidal,
// docs/model.md §3): a Sphere with its masses welded at the centre, thrown sliding at 2 m/s without spin onto the
// slipping contact, creeps towards rolling inside the friction cone (F = v / slip: at most 18 N against the 52-N
// bound) with the relaxation time slip / W, about 15 ms (the point's effective mass 1 / W is small: the light shell
// turns easily). Its speed after 0.03 s, against the step: the error from a step of 0.0003125 s falls by 4 with each
// halving of the step under the trapezoidal rule and by 2 under implicit Euler (ODE's row). Measured: 8.5e-4,
// 2.1e-4, 5.1e-5 m/s at dt 0.01, 0.005, 0.0025 (implicit: 6.5e-3, 3.3e-3, 1.6e-3).
TEST(Sphere, TheSlipsViscousLawIsSecondOrderInTheStep) {
  auto speedAfterThrow = [](double dt, SlipRule rule) {
    Config s = foamContact(dt);
    s.physics.contact.slip_rule = rule;
    s.robot.range = 0.0;
    s.robot.servo.enabled = false;
    Rng rng(1);
    Robot r(s.robot, s.physics, rng);
    run(r, 2.0, {0, 0, 0});  // settled on the soft contact
    RobotProbe(r).setShellVelocity({2.0, 0, 0}, {0, 0, 0});
    run(r, 0.03, {0, 0, 0});
    return norm3(r.observe().velocity);
  };
  for (SlipRule rule : {SlipRule::Trapezoidal, SlipRule::Implicit}) {
    const double reference = speedAfterThrow(0.0003125, rule);
    std::vector<double> error;
    for (double dt : {0.01, 0.005, 0.0025}) error.push_back(std::abs(speedAfterThrow(dt, rule) - reference));
    for (int k = 0; k + 1 < 3; ++k) {
      const double order = std::log2(error[k] / error[k + 1]);
      if (rule == SlipRule::Trapezoidal) {
        EXPECT_LT(error[0], 1.5e-3);
        EXPECT_GT(order, 1.7) << "halving " << k;
      } else {
        EXPECT_LT(order, 1.3) << "halving " << k;
      }
    }
  }
}

// Where the step does not resolve the slip's relaxation (slip 0.005 m/(N s): tau about 0.7 ms against dt 0.01), the
// slip's rule moves towards implicit Euler (theta = 1 - tau / h, about 0.93), so that the slip velocity relaxes
// without changing sign; the trapezoidal rule itself would reverse it every step (a factor -0.76). The thrown
// Sphere's contact point (v_x - R w_y) stays >= 0 and is rolling within 0.1 s.
TEST(Sphere, AStiffSlipRelaxesWithoutReversing) {
  Config s = foamContact(0.01);
  s.physics.contact.slip = 0.005;
  s.robot.range = 0.0;
  s.robot.servo.enabled = false;
  Rng rng(1);
  Robot r(s.robot, s.physics, rng);
  run(r, 2.0, {0, 0, 0});
  RobotProbe(r).setShellVelocity({2.0, 0, 0}, {0, 0, 0});
  double slip = 2.0;
  for (int k = 0; k < 10; ++k) {
    r.step();
    const Observation o = r.observe();
    // The material point R under the centre (docs/model.md §3: the rolling radius is R, whatever the sinking).
    const double v = o.velocity[0] - r.definition().radius * o.omega[1];
    EXPECT_GE(v, -1e-9) << "step " << k << ": the slip velocity reversed";
    EXPECT_LE(v, slip + 1e-12) << "step " << k;
    slip = v;
  }
  EXPECT_LT(slip, 1e-3);
}

// Slip costs nothing while nothing pushes sideways: a Sphere whose masses are welded at its centre (robot.range 0)
// coasts at its speed on the slipping contact, as in ODE (bench/ode-check: 1-5 m/s kept to 2e-5 over 60 s), at
// any step. Measured: energy and speed kept to round-off, the masses at 0 to 1e-17 m.
TEST(Sphere, CoastsWithoutLossOnTheSlippingContactWithFixedMasses) {
  for (double dt : {0.01, 0.005, 0.0025}) {
    Config s = foamContact(dt);
    s.robot.range = 0.0;
    s.robot.servo.enabled = false;
    Rng rng(1);
    Robot r(s.robot, s.physics, rng);
    RobotProbe(r).setShellVelocity({3.0, 0, 0}, {0, 6.0, 0});
    const double e0 = r.observe().energy();
    run(r, 60.0, {0, 0, 0});
    const Observation o = r.observe();
    EXPECT_NEAR(o.energy(), e0, 1e-6 * e0) << "dt " << dt;
    EXPECT_NEAR(norm3(o.velocity), 3.0, 1e-6) << "dt " << dt;
    EXPECT_LT(o.contact.slip_speed, 1e-6) << "dt " << dt;
    for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(o.sliders[i]), 1e-12) << "dt " << dt;
  }
}

// The servos' physical effect over the step: a Sphere rolling at 5 m/s with its masses held at the centre by the
// April servo is slowed towards one speed by the servos' leaky integral (docs/model.md §2), which swings the masses
// as the shell turns. With the integral's error linear over the step that speed is the same at any step; held at its
// end value (the original's per-step law) it is 1.5 % slower at dt 0.01 than at 0.0025. Measured after 60 s from 5
// m/s on the April-2007 contact (`build/bench/gso_bench_ode_check coast 1 physics.dt=DT
// physics.contact.preset=foam_2007_04 robot.servo.integral_rule=RULE`): 2.5315 and 2.5287 m/s at dt 0.01 and 0.0025
// linear, 2.4761 and 2.5146 held.
TEST(Sphere, AServoHeldCoastKeepsItsSpeedAtAnyStep) {
  const auto coast = [](IntegralRule rule, double dt) {
    Config s = foamContact(dt);
    s.robot.servo.integral_rule = rule;
    Rng rng(1);
    Robot r(s.robot, s.physics, rng);
    RobotProbe(r).setShellVelocity({5.0, 0, 0}, {0, 10.0, 0});
    run(r, 60.0, {0, 0, 0});
    return norm3(r.observe().velocity);
  };
  const double linear = coast(IntegralRule::Linear, 0.01), linear_fine = coast(IntegralRule::Linear, 0.0025);
  EXPECT_LT(linear, 4.0) << "the integral slows the coast";
  EXPECT_NEAR(linear / linear_fine, 1.0, 2e-3) << linear << " and " << linear_fine << " m/s";
  const double held = coast(IntegralRule::Held, 0.01), held_fine = coast(IntegralRule::Held, 0.0025);
  EXPECT_LT(held / held_fine, 0.99) << held << " and " << held_fine << " m/s";
}

// The soft contact carries the 3.3-kg Sphere at weight / k = 3.40 cm below its radius at rest (ODE adds its
// 1-mm surface layer: 3.50 cm), and the Sphere stays there; the rolling radius stays R, as the friction acts on
// the material point straight under the centre (docs/model.md §3).
TEST(Sphere, SinksIntoTheFoamContactByItsWeightOverTheStiffness) {
  const Config s = foamContact(0.01);
  Rng rng(1);
  Robot r(s.robot, s.physics, rng);
  const double sink = 3.3 * 9.81 / s.physics.contact.stiffness;
  EXPECT_NEAR(sink, 0.0340, 5e-5);
  EXPECT_NEAR(r.observe().position[2], 0.5 - sink, 1e-12);
  run(r, 10.0, {0, 0, 0});
  EXPECT_NEAR(r.observe().position[2], 0.5 - sink, 1e-4);
  EXPECT_NEAR(r.observe().contact.normal_force, 3.3 * 9.81, 0.05);
}

// foam_2007_04's normal row (physics.contact.preset, src/scene/scene_params.cpp) is ODE's implicit row of
// ode_foam_2007_04 at the program's dt of 0.01 s, written as the spring at the step's start and the damper kd + k x
// 0.01: at that step the two normal rows give the same trajectory to the bit (on one slip rule; the presets' slip
// rules differ), at another they differ by the damper k x dt that only the implicit row changes with the step.
TEST(Sphere, TheContactLawIsODEsImplicitRowAtTheProgramsStep) {
  auto drive = [](double dt, NormalContact normal, double damping) {
    Config s = foamContact(dt);
    s.physics.contact.normal = normal;
    s.physics.contact.damping = damping;
    Rng rng(1);
    Robot r(s.robot, s.physics, rng);
    const int steps = static_cast<int>(std::lround(30.0 / dt));
    for (int k = 0; k < steps; ++k) {
      const double t = k * dt;
      sineDriveStep(r, t);
    }
    return r.observe();
  };
  const double kd = foamContact(0.01).physics.contact.damping, k = foamContact(0.01).physics.contact.stiffness;
  const Observation ode = drive(0.01, NormalContact::Implicit, kd);
  const Observation law = drive(0.01, NormalContact::SemiImplicit, kd + k * 0.01);
  EXPECT_EQ(law.position, ode.position);
  EXPECT_EQ(law.velocity, ode.velocity);
  EXPECT_EQ(law.omega, ode.omega);
  const Observation ode_fine = drive(0.005, NormalContact::Implicit, kd);
  const Observation law_fine = drive(0.005, NormalContact::SemiImplicit, kd + k * 0.01);
  EXPECT_NE(law_fine.position, ode_fine.position);
}

// The welded Sphere (range 0, servo off) at rest on its contact, given v_z = 0.05 m/s upward: it stays in contact
// and rings. Returns the decay rate of the peaks of z over 4 s [1/s] and the ringing's frequency [rad/s].
std::pair<double, double> ringing(Config s) {
  s.robot.range = 0.0;
  s.robot.servo.enabled = false;
  Rng rng(1);
  Robot r(s.robot, s.physics, rng);
  const double z0 = r.observe().position[2];
  RobotProbe(r).setShellVelocity({0, 0, 0.05}, {0, 0, 0});
  std::vector<double> t, a;
  double prev2 = z0, prev = z0;
  const double dt = s.physics.dt;
  for (int i = 1; i * dt <= 4.0 + 1e-9; ++i) {
    r.step();
    EXPECT_GT(r.observe().contact.points, 0) << "the ringing stays in contact";
    const double z = r.observe().position[2];
    if (prev > prev2 && prev >= z && prev - z0 > 1e-7) {
      t.push_back((i - 1) * dt);
      a.push_back(prev - z0);
    }
    prev2 = prev;
    prev = z;
  }
  if (t.size() < 3) return {0.0, 0.0};
  const size_t n = t.size() - 1;
  return {std::log(a[0] / a[n]) / (t[n] - t[0]), 2 * M_PI * static_cast<double>(n) / (t[n] - t[0])};
}

// physics.contact.normal = semi_implicit takes the spring at the step's start and the damper in the impulse
// solve: the foam contact rings at its own damping c/2m = 1.479 1/s and frequency at any step (the implicit row
// adds a damper k h: 2.83 1/s at dt 0.01, 1.83 at 0.0025; bench/contact_bounce.cpp).
TEST(Sphere, TheSemiImplicitContactRingsAtItsOwnDampingAtAnyStep) {
  const double m = 0.3 + 3 * 1.0;
  for (double dt : {0.01, 0.005, 0.0025}) {
    Config s = foamContact(dt);
    const double k = s.physics.contact.stiffness, c = s.physics.contact.damping;
    const double sigma = c / (2 * m), omega = std::sqrt(k / m - sigma * sigma);
    s.physics.contact.normal = NormalContact::SemiImplicit;
    const auto [rate, frequency] = ringing(s);
    EXPECT_NEAR(rate, sigma, 0.02 * sigma) << "dt " << dt;
    EXPECT_NEAR(frequency, omega, 0.01 * omega) << "dt " << dt;
    s.physics.contact.normal = NormalContact::Implicit;
    EXPECT_GT(ringing(s).first, sigma + 0.25 * dt * k / m) << "the implicit row's own damper k h, dt " << dt;
  }
}

TEST(Sphere, TheSemiImplicitContactSinksByItsWeightAndRefusesAStepItCannotTake) {
  Config s = foamContact(0.01);
  s.physics.contact.normal = NormalContact::SemiImplicit;
  {
    Rng rng(1);
    Robot r(s.robot, s.physics, rng);
    run(r, 10.0, {0, 0, 0});
    EXPECT_NEAR(r.observe().position[2], 0.5 - 3.3 * 9.81 / s.physics.contact.stiffness, 1e-4);
  }
  // The firm ground at dt 0.03: dt sqrt(k/m) = 0.03 sqrt(2e4 / 2.3) = 2.8, past symplectic Euler's limit of 2.
  Config firm;
  firm.physics.contact.normal = NormalContact::SemiImplicit;
  firm.physics.dt = 0.03;
  Rng rng(1);
  Robot r(firm.robot, firm.physics, rng);
  try {
    r.step();
    ADD_FAILURE() << "an unstable step was taken";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("semi_implicit is unstable"), std::string::npos) << e.what();
    EXPECT_EQ(e.quantity(), "contact");
  }
  firm.physics.dt = 0.01;
  firm.physics.contact.damping = 0.0;
  EXPECT_THROW(Robot(firm.robot, firm.physics, rng), UserError);
}

}  // namespace
}  // namespace gso::physics

namespace gso::physics {
namespace {

// The mean energy over [10, 30] s and over [130, 150] s of a passive robot: servo off, a random orientation, no
// rolling torque, on the firm no-slip ground. Its masses settle on their stops and it rocks as one rigid body,
// rolling without slip; nothing can give it energy.
std::pair<double, double> passiveEnergy(const std::string& type, double dt, std::uint64_t seed) {
  Config s;
  s.robot.type = type;
  if (type == "barrel") {
    s.robot.shell_mass = 1.0;
    s.robot.range = 0.3;
  }
  s.robot.servo.enabled = false;
  s.robot.initial_orientation = InitialOrientation::Random;
  s.physics.dt = dt;
  s.physics.contact.rolling_friction = 0.0;
  Rng rng(seed);
  Robot r(s.robot, s.physics, rng);
  run(r, 0.0, {0, 0, 0});
  double early = 0.0, late = 0.0;
  int n_early = 0, n_late = 0;
  const int steps = static_cast<int>(std::lround(150.0 / dt));
  for (int k = 1; k <= steps; ++k) {
    r.step();
    const double t = k * dt;
    if (t >= 10.0 && t < 30.0) early += r.observe().energy(), ++n_early;
    if (t >= 130.0) late += r.observe().energy(), ++n_late;
  }
  return {early / n_early, late / n_late};
}

// docs/model.md §4: the momentum integrator's drift turns the shell at the step's mean angular velocity, and its
// transport keeps the angular momentum about the centre of mass. Before, the rotation took the angular velocity of
// the step's start and the rocking Sphere gained energy in proportion to the step (seeds 4, 7, 8: +0.05 to
// +0.08 J over 300 s at dt 0.01, +0.013 to +0.04 at 0.0025, and the masses were thrown off their stops within
// 10 minutes). Measured now over [10, 30] s against [130, 150] s: every seed loses (Sphere, seeds 1-8: 0.0003 to
// 0.03 J; the loss shrinks with the step).
TEST(Sphere, APassiveRigidSphereRollingWithoutSlipNeverGainsEnergy) {
  for (double dt : {0.01, 0.005, 0.0025}) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      const auto [early, late] = passiveEnergy("sphere", dt, seed);
      EXPECT_LE(late, early + 1e-5) << "dt " << dt << ", seed " << seed;
    }
  }
}

TEST(Barrel, APassiveRigidBarrelRollingWithoutSlipNeverGainsEnergy) {
  for (double dt : {0.01, 0.005, 0.0025}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const auto [early, late] = passiveEnergy("barrel", dt, seed);
      EXPECT_LE(late, early + 1e-5) << "dt " << dt << ", seed " << seed;
    }
  }
}

// Nothing acts on a robot tumbling in free space but its own stops: it keeps its energy. Its masses are pressed
// onto their stops by the spin (5 rad/s about a tilted axis). Measured at dt 0.01 over 60 s: 4e-5 (the drift at
// the start's angular velocity lost 14 % and, with the angular momentum about the shell's centre carried instead,
// 73 %).
TEST(Sphere, AFreelyTumblingRobotKeepsItsEnergy) {
  Config s;
  s.physics.gravity = 0.0;
  s.robot.servo.enabled = false;
  Rng rng(1);
  Robot r(s.robot, s.physics, rng);
  RobotProbe(r).setShellPosition({0, 0, 5});
  RobotProbe(r).setSliders({0.195, 0.195, -0.195}, {0, 0, 0});
  RobotProbe(r).setShellVelocity({0.1, 0, 0}, {0.3, -0.2, 5.0});
  run(r, 1.0, {0, 0, 0});  // the masses settle on their stops
  const double e1 = r.observe().energy();
  run(r, 59.0, {0, 0, 0});
  EXPECT_NEAR(r.observe().energy(), e1, 1e-3 * e1);
}

// The open-loop sine drive of scenes/sphere_sine.yaml without rolling torque, as the mean over 16 sets of
// phases (phi_i + k d_i, as bench/ode-check drives it) of the 600-s mean speed, sampled at the 50-Hz control
// steps: the same within 2 % at dt 0.005 and 0.0025 s. Measured: 1.925, 1.989 and 2.018 m/s at dt 0.01, 0.005
// and 0.0025 (standard error over the phases 0.012-0.029); the drift at the start's angular velocity gave 1.545,
// 1.713, 1.863 and 1.995 at dt 0.01, 0.005, 0.0025 and 0.001 (8 phases).
double sineDriveSpeed(double dt) {
  const double f[3] = {0.25, 0.15, 0.2}, phi0[3] = {0.0, 1.0, 2.0}, d[3] = {0.9, 1.7, 2.3};
  double total = 0.0;
  const int phases = 16;
  for (int k = 0; k < phases; ++k) {
    Config s;
    s.physics.dt = dt;
    s.physics.contact.rolling_friction = 0.0;
    Rng rng(1);
    Robot r(s.robot, s.physics, rng);
    const int interval = static_cast<int>(std::lround(0.02 / dt));
    const int control_steps = static_cast<int>(std::lround(600.0 / 0.02));
    double speed = 0.0;
    for (int n = 0; n < control_steps; ++n) {
      double y[3];
      for (int i = 0; i < 3; ++i) y[i] = 0.8 * std::sin(2 * M_PI * f[i] * n * 0.02 + phi0[i] + k * d[i]);
      r.setMotors(y);
      for (int j = 0; j < interval; ++j) r.step();
      speed += norm3(r.observe().velocity);
    }
    total += speed / control_steps;
  }
  return total / phases;
}

TEST(Sphere, TheSineDriveRollsAtTheSameSpeedAtAnyStep) {
  const double fine = sineDriveSpeed(0.0025);
  EXPECT_NEAR(sineDriveSpeed(0.005), fine, 0.02 * fine);
  EXPECT_GT(fine, 1.0) << "the drive should roll the Sphere";
}

}  // namespace
}  // namespace gso::physics
