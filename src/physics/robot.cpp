#include "physics/robot.h"
#include "physics/robot_probe.h"

#include <Simbody.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "core/error.h"
#include "core/state_io.h"
#include "physics/impulse_solver.h"
#include "physics/servo.h"

namespace gso::physics {

using namespace SimTK;

namespace {

constexpr int kMaxContacts = 2;

// The elements of a Simbody vector as an array: its operator[] is an out-of-line call per element. Every vector
// used here (the state's q and u, the work space) is contiguous.
double* elements(Vector& v) {
  GSO_CHECK(v.size() == 0 || v.hasContiguousData(), "a Simbody vector without contiguous elements");
  return v.size() == 0 ? nullptr : v.updContiguousScalarData();
}

// Rotations that map the slider frame's x axis onto body axis i (Simbody sliders move along x).
Rotation sliderFrame(int i) {
  if (i == 0) return Rotation();
  if (i == 1) return Rotation(Pi / 2, ZAxis);
  return Rotation(-Pi / 2, YAxis);
}

// A contact row: a unit force along world axis `axis` at the offset r from the shell's origin, as the spatial row
// [(r x e)^T, e^T] on the shell's six speeds (moment about the origin, force).
Eigen::Matrix<double, 1, 6> contactRow(const Vec3& r, int axis) {
  Vec3 e(0);
  e[axis] = 1;
  const Vec3 moment = cross(r, e);
  Eigen::Matrix<double, 1, 6> row;
  row << moment[0], moment[1], moment[2], e[0], e[1], e[2];
  return row;
}

// The contact rows of one touching point at the offset r from the shell's centre (ground frame), appended to J from
// row `rows` on, which moves past them: its normal row (when `normal`) and its tangential x and y rows (when
// `tangential`), the normal first or last. Returns the first row of each (-1: none). The one assembly of the contact
// rows, for the impulses (solveImpulses: the normal first) and the predictor's projection (projectOntoConstraints:
// the normal last; each keeps its order, which its solve's round-off depends on).
struct PointRows {
  int normal = -1;
  int tangential = -1;
};
template <typename Rows>
PointRows addContactRows(Rows& J, int& rows, const Vec3& r, bool normal, bool tangential, bool normal_first) {
  PointRows at;
  const auto add = [&](int axis) {
    J.row(rows) = contactRow(r, axis);
    return rows++;
  };
  if (normal && normal_first) at.normal = add(2);
  if (tangential) {
    at.tangential = add(0);
    add(1);
  }
  if (normal && !normal_first) at.normal = add(2);
  return at;
}

}  // namespace

// The positions (and speeds) a cached value was computed at, compared bit for bit: the cache is valid exactly while the
// state is the one it was computed from, whatever changed the state (a step, a restore, a probe), with no flag to
// reset by hand.
class StateKey {
 public:
  bool matches(const State& s, bool with_u) const {
    return set_ && same(s.getQ(), q_) && (!with_u || same(s.getU(), u_));
  }
  void set(const State& s, bool with_u) {
    copy(s.getQ(), q_);
    if (with_u) copy(s.getU(), u_);
    set_ = true;
  }
  void clear() { set_ = false; }

 private:
  // The elements as they are stored (Simbody's operator[] is an out-of-line call per element), compared as bits.
  static const double* data(const Vector& v) {
    GSO_CHECK(v.size() == 0 || v.hasContiguousData(), "a Simbody vector without contiguous elements");
    return v.size() == 0 ? nullptr : v.getContiguousScalarData();
  }
  static bool same(const Vector& v, const std::vector<double>& w) {
    return static_cast<size_t>(v.size()) == w.size() &&
           (w.empty() || std::memcmp(data(v), w.data(), w.size() * 8) == 0);
  }
  static void copy(const Vector& v, std::vector<double>& w) {
    const double* d = data(v);
    w.assign(d, d + v.size());
  }
  bool set_ = false;
  std::vector<double> q_, u_;
};

struct ContactPoint {
  Vec3 station;   // on the shell, body frame
  Vec3 offset;    // from the shell origin to the point, ground frame
  double depth;   // [m] penetration at the start of the step
  double normal;  // explicit contact: the normal force [N] applied this step
};

// A robot's data (as MuJoCo's mjData is a model's): its state, Simbody's (q, u and their caches) and the rest of
// RobotState's, and the step's work space. Only RobotModel::Impl's const stepping functions write it.
struct RobotData {
  State state;

  std::vector<Servo> servos;
  std::array<double, kMaxSliders> targets{};
  std::array<double, kMaxSliders> servo_force{};  // [N] held over the physics step
  double h = 0.01;                                // [s] the current substep

  // Work space, allocated once.
  Vector mobility_forces, udot, u_star, u_free, u_predicted, u_start, qdot, generalized, column, momentum,
      momentum_force, impulse;
  Vector_<SpatialVec> body_forces, body_accelerations;
  std::vector<Vector> columns;                         // M^-1 J^T for each impulse row
  std::array<Vector, kMaxSliders> projection_columns;  // projectOntoConstraints' M^-1 e_i for the stopped sliders
  ImpulseProblem problem;
  Eigen::LLT<Eigen::Matrix<double, 6, 6>> shell_abi;  // of the shell's articulated-body inertia P
  StateKey shell_abi_key;                             // the positions shell_abi is of
  RowVector lambda;
  std::array<ContactPoint, kMaxContacts> contacts{};
  int num_contacts = 0;
  ContactObservation contact_state;  // of the last step's impulse solve
  // The state `momentum` is the generalized momentum of, as the momentum scheme carries it (M(q) u of that state
  // up to round-off); a state it is not of (after a velocity step, a restore without it, a probe) has its M(q) u.
  StateKey momentum_key;
  long long step_count = 0;
  int step_sweeps = 0;         // the impulse solves' sweeps in the step being taken
  bool step_converged = true;  // ... and whether each converged
  double time = 0.0;  // [s] at the end of the step being taken, a multiple of the step (no round-off builds up)
};

// The model: the definition, the parameters and the Simbody system with its index tables, built once (build())
// and never changed; and the step, as its const functions of a robot's data (RobotData). Simbody's System, matter
// subsystem and mobilized bodies are handles whose realisations and operators write their results into the State
// they are given. They are not free of writes, though: a System counts its realisations in mutable statistics, so
// robots of one model are for one thread at a time (a batch builds one model per run).
struct RobotModel::Impl {
  RobotParams rp;
  PhysicsParams pp;
  RobotDefinition def;
  bool cylinder = false;
  int num_sliders = 3;
  double radius = 0.5, half_length = 0.5, stop = 0.195, travel = 0.15;

  MultibodySystem system;
  SimbodyMatterSubsystem matter{system};
  // The shell's six degrees of freedom as a translation (on a massless carrier) and a ball joint rather than
  // one Free mobilizer: the same motion and speeds, but Simbody then inverts two 3x3 articulated inertias in
  // closed form instead of a 6x6 one through LAPACK, which was a fifth of the step (docs/model.md §4).
  MobilizedBody::Translation carrier;
  MobilizedBody::Ball shell;
  std::vector<MobilizedBody::Slider> sliders;
  std::vector<double> body_mass;  // by MobilizedBodyIndex
  double total_mass = 0.0;        // [kg]
  int first_quaternion_q = 0;
  int shell_w = 0;  // the first of the shell's angular-velocity speeds (ground frame)
  int shell_v = 0;  // the first of its linear-velocity speeds (ground frame)
  std::array<int, kMaxSliders> slider_u{};
  std::array<int, kMaxSliders> slider_q{};
  State default_state;  // realised through Stage::Model: what each robot's state starts as

  void build();

  // The step, on a robot's data.
  void start(RobotData& d, Rng& rng) const;
  // The shell's velocities in the ground frame, straight from the generalized speeds (valid at Stage::Position,
  // before the velocities are realised): the carrier and the ball joint's frames are aligned with the ground.
  Vec3 shellAngularVelocity(const RobotData& d) const {
    const Vector& u = d.state.getU();
    return Vec3(u[shell_w], u[shell_w + 1], u[shell_w + 2]);
  }
  Vec3 shellLinearVelocity(const RobotData& d) const {
    const Vector& u = d.state.getU();
    return Vec3(u[shell_v], u[shell_v + 1], u[shell_v + 2]);
  }
  // The shell's six speeds (angular, then linear) of a vector of generalized speeds.
  Eigen::Matrix<double, 6, 1> shellSpeeds(const Vector& u) const {
    Eigen::Matrix<double, 6, 1> V;
    for (int k = 0; k < 3; ++k) {
      V[k] = u[shell_w + k];
      V[3 + k] = u[shell_v + k];
    }
    return V;
  }
  // Slider i's axis in the ground frame, given the shell's rotation R (valid at Stage::Position).
  Vec3 sliderAxis(const Rotation& R, int i) const { return R * Vec3(UnitVec3(CoordinateAxis(def.slider_axes[i]))); }
  // Slider i's position [m]: its one q, read by index (MobilizedBody::getOneQ looks the index up at every call).
  double sliderQ(const RobotData& d, int i) const { return d.state.getQ()[slider_q[i]]; }
  int contactCandidates(const RobotData& d, std::array<Vec3, kMaxContacts>& world_points) const;
  void applyForces(RobotData& d) const;
  void solveImpulses(RobotData& d) const;
  template <typename Rows>
  void observeContacts(RobotData& d, const Rows& J, int contact_blocks,
                       const std::array<double, kMaxImpulseRows>& slip_carry,
                       const Eigen::Matrix<double, 6, 1>& V_start) const;
  void factorShellInertia(RobotData& d) const;
  void addShellResponse(const RobotData& d, const Eigen::Matrix<double, 6, 1>& dV, Vector& u) const;
  void integratePositions(RobotData& d) const;
  void drift(RobotData& d, const Vector& u) const;
  void substep(RobotData& d) const;
  void momentumStep(RobotData& d) const;
  void stepServos(RobotData& d) const;
  void calcMomentumForce(const RobotData& d, Vector& g) const;
  Vec3 centreOfMassOffset(const RobotData& d) const;
  void transportMomentum(RobotData& d, const Vec3& offset_before, Vector& u, Eigen::Matrix<double, 6, 1>* shift) const;
  void projectOntoConstraints(RobotData& d, Vector& u) const;
  void checkFinite(const RobotData& d) const;
  double potentialEnergy(const RobotData& d) const;
};

// A robot: its model, shared, and its own data.
struct Robot::Impl {
  std::shared_ptr<const RobotModel> model_ptr;
  const RobotModel::Impl& model;
  RobotData data;

  explicit Impl(std::shared_ptr<const RobotModel> m) : model_ptr(std::move(m)), model(*model_ptr->impl_) {}
};

RobotModel::RobotModel() : impl_(std::make_unique<Impl>()) {}
RobotModel::~RobotModel() = default;

std::shared_ptr<const RobotModel> RobotModel::build(const RobotParams& robot, const PhysicsParams& physics) {
  std::shared_ptr<RobotModel> model(new RobotModel());
  model->impl_->rp = robot;
  model->impl_->pp = physics;
  model->impl_->build();
  return model;
}

const RobotDefinition& RobotModel::definition() const { return impl_->def; }
const RobotParams& RobotModel::robotParams() const { return impl_->rp; }
const PhysicsParams& RobotModel::physicsParams() const { return impl_->pp; }

Robot::Robot(const RobotParams& robot, const PhysicsParams& physics, Rng& rng)
    : Robot(RobotModel::build(robot, physics), rng) {}

Robot::Robot(std::shared_ptr<const RobotModel> model, Rng& rng) {
  GSO_CHECK(model != nullptr, "a robot of no model");
  impl_ = std::make_unique<Impl>(std::move(model));
  impl_->model.start(impl_->data, rng);
}

Robot::~Robot() = default;

const std::shared_ptr<const RobotModel>& Robot::model() const { return impl_->model_ptr; }

void RobotModel::Impl::build() {
  def = defineRobot(rp);
  if (!(pp.dt > 0)) throw UserError("parameter 'physics.dt' must be positive, got " + std::to_string(pp.dt));
  if (pp.contact.normal == NormalContact::SemiImplicit && !(pp.contact.damping > 0)) {
    throw UserError("physics.contact.normal = semi_implicit needs physics.contact.damping > 0 (got " +
                    std::to_string(pp.contact.damping) + "): its row is the damper's");
  }
  cylinder = def.shape == ShellShape::Cylinder;
  num_sliders = def.numSliders();
  radius = def.radius;
  half_length = def.half_length;
  travel = def.travel;
  stop = def.stop;

  const UnitInertia shell_unit(Vec3(def.shell_unit_inertia[0], def.shell_unit_inertia[1], def.shell_unit_inertia[2]));
  Body::Rigid shell_body(MassProperties(def.shell_mass, Vec3(0), shell_unit));
  carrier = MobilizedBody::Translation(matter.Ground(), Transform(), Body::Massless(), Transform());
  shell = MobilizedBody::Ball(carrier, Transform(), shell_body, Transform());
  Body::Rigid mass_body(MassProperties(def.mass, Vec3(0), UnitInertia::sphere(def.mass_radius)));
  for (int i = 0; i < num_sliders; ++i) {
    const Rotation frame = sliderFrame(def.slider_axes[i]);
    sliders.emplace_back(shell, Transform(frame), mass_body, Transform(frame));
  }
  body_mass.assign(matter.getNumBodies(), 0.0);
  body_mass[shell.getMobilizedBodyIndex()] = def.shell_mass;
  for (auto& s : sliders) body_mass[s.getMobilizedBodyIndex()] = def.mass;
  total_mass = def.shell_mass + num_sliders * def.mass;

  default_state = system.realizeTopology();
  system.realizeModel(default_state);
  first_quaternion_q = shell.getFirstQIndex(default_state);
  shell_w = shell.getFirstUIndex(default_state);
  shell_v = carrier.getFirstUIndex(default_state);
  for (int i = 0; i < num_sliders; ++i) {
    slider_u[i] = sliders[i].getFirstUIndex(default_state);
    slider_q[i] = sliders[i].getFirstQIndex(default_state);
  }
}

// The robot at its initial conditions: at rest on the ground at its static sinking depth, in the scene's orientation.
void RobotModel::Impl::start(RobotData& d, Rng& rng) const {
  d.state = default_state;

  // Initial pose: at rest on the ground at its static sinking depth, so that it starts in equilibrium.
  const Rotation3 R =
      rp.initial_orientation == InitialOrientation::Random ? def.random_orientation(rng) : def.rest_orientation;
  const Rotation R_GB(Mat33(R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8]), true);
  const int points_down = cylinder ? 2 : 1;
  const double sink = total_mass * pp.gravity / (points_down * pp.contact.stiffness);
  const double x0 = rp.initial_position.size() > 0 ? rp.initial_position[0] : 0.0;
  const double y0 = rp.initial_position.size() > 1 ? rp.initial_position[1] : 0.0;
  carrier.setQToFitTranslation(d.state, Vec3(x0, y0, radius - sink));
  shell.setQToFitRotation(d.state, R_GB);

  for (int i = 0; i < num_sliders; ++i) d.servos.emplace_back(def.servo, pp.dt);

  const int nu = d.state.getNU();
  d.mobility_forces.resize(nu);
  d.udot.resize(nu);
  d.u_star.resize(nu);
  d.u_free.resize(nu);
  d.u_predicted.resize(nu);
  d.u_start.resize(nu);
  d.momentum.resize(nu);
  d.momentum_force.resize(nu);
  d.impulse.resize(nu);
  d.qdot.resize(d.state.getNQ());
  d.generalized.resize(nu);
  d.column.resize(nu);
  d.body_forces.resize(matter.getNumBodies());
  d.body_accelerations.resize(matter.getNumBodies());
  d.columns.assign(kMaxImpulseRows, Vector(nu, 0.0));
  for (Vector& c : d.projection_columns) c.resize(nu);
  system.realize(d.state, Stage::Velocity);
}

int RobotModel::Impl::contactCandidates(const RobotData& d, std::array<Vec3, kMaxContacts>& p) const {
  const Transform& X = shell.getBodyTransform(d.state);
  if (!cylinder) {
    p[0] = X.p() - Vec3(0, 0, radius);
    return 1;
  }
  // The lowest point of each end rim: the downward direction projected onto the end plane.
  const UnitVec3 a = X.R().z();
  const Vec3 down(0, 0, -1);
  Vec3 rim = down - dot(down, a) * a;
  const double n = rim.norm();
  rim = n > 1e-9 ? Vec3(rim / n) : Vec3(X.R().x());  // standing on an end cap: any rim point will do
  p[0] = X.p() + half_length * a + radius * rim;
  p[1] = X.p() - half_length * a + radius * rim;
  return 2;
}

void RobotModel::Impl::applyForces(RobotData& d) const {
  d.body_forces = SpatialVec(Vec3(0), Vec3(0));
  d.mobility_forces = 0;
  for (MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
    d.body_forces[b][1] = Vec3(0, 0, -body_mass[b] * pp.gravity);
  }
  for (int i = 0; i < num_sliders; ++i) d.mobility_forces[slider_u[i]] += d.servo_force[i];

  // Normal contact: a spring-damper per point that penetrates the ground.
  std::array<Vec3, kMaxContacts> points;
  const int candidates = contactCandidates(d, points);
  const Transform& X = shell.getBodyTransform(d.state);
  d.num_contacts = 0;
  for (int c = 0; c < candidates; ++c) {
    const double depth = -points[c][2];
    if (depth <= 0) continue;
    const Vec3 station = ~X * points[c];
    if (pp.contact.normal != NormalContact::Explicit) {
      // The normal d.impulse comes from the d.impulse solve (solveImpulses).
      d.contacts[d.num_contacts++] = ContactPoint{station, points[c] - X.p(), depth, 0.0};
      continue;
    }
    const Vec3 v = shellLinearVelocity(d) + cross(shellAngularVelocity(d), points[c] - X.p());
    const double normal = pp.contact.stiffness * depth - pp.contact.damping * v[2];
    if (normal <= 0) continue;
    shell.applyForceToBodyPoint(d.state, station, Vec3(0, 0, normal), d.body_forces);
    d.contacts[d.num_contacts++] = ContactPoint{station, points[c] - X.p(), depth, normal};
  }

  // Rolling friction (a viscous torque while touching the ground) and the optional spin damping.
  const Vec3 w = shellAngularVelocity(d);
  Vec3 torque(0);
  if (d.num_contacts > 0 && pp.contact.rolling_friction > 0) {
    const Vec3 opposed = pp.contact.rolling_axes == RollingAxes::All ? w : Vec3(w[0], w[1], 0);
    torque -= pp.contact.rolling_friction * opposed;
  }
  if (pp.contact.spin_damping > 0 && std::abs(w[2]) > pp.contact.spin_damping_threshold) {
    torque[2] -= pp.contact.spin_damping * w[2];
  }
  d.body_forces[shell.getMobilizedBodyIndex()][0] += torque;
}

// Factors the shell's articulated-body inertia P (about its centre, ground frame; angular rows first) once per
// (sub)step. The shell is the root of the tree on six degrees of freedom, so M^-1 restricted to its speeds is P^-1
// (the first solve of the articulated-body algorithm).
void RobotModel::Impl::factorShellInertia(RobotData& d) const {
  if (d.shell_abi_key.matches(d.state, false)) return;
  matter.realizeArticulatedBodyInertias(d.state);
  const SpatialMat P = matter.getArticulatedBodyInertia(d.state, shell.getMobilizedBodyIndex()).toSpatialMat();
  Eigen::Matrix<double, 6, 6> Pe;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) Pe(i, j) = P(i / 3, j / 3)(i % 3, j % 3);
  }
  d.shell_abi.compute(Pe);
  d.shell_abi_key.set(d.state, false);
}

// u += M^-1 F for a generalized force F (impulse) on the shell's speeds alone, given dV = P^-1 F: the
// articulated-body algorithm's outward pass in closed form. The shell's speeds change by dV = (dw, dv); a mass on
// its frictionless slider keeps its velocity along the slider, so that its speed relative to the shell changes
// by -a_i . (dv + dw x r_i).
void RobotModel::Impl::addShellResponse(const RobotData& d, const Eigen::Matrix<double, 6, 1>& dV,
                                        Vector& u_vector) const {
  const Vec3 dw(dV[0], dV[1], dV[2]), dv(dV[3], dV[4], dV[5]);
  double* u = elements(u_vector);
  for (int k = 0; k < 3; ++k) {
    u[shell_w + k] += dw[k];
    u[shell_v + k] += dv[k];
  }
  const Rotation& R = shell.getBodyRotation(d.state);
  for (int i = 0; i < num_sliders; ++i) {
    const Vec3 a = sliderAxis(R, i);
    // (The dw x r_i term is zero for a slider through the centre, a_i . (dw x q_i a_i) = 0; kept as the general
    // form, and so that the outputs stay those of docs/results to the bit.)
    u[slider_u[i]] -= dot(a, dv + cross(dw, sliderQ(d, i) * a));
  }
}

void RobotModel::Impl::solveImpulses(RobotData& d) const {
  const double dt = d.h;
  const bool normal_rows = pp.contact.normal != NormalContact::Explicit;
  // The share of the spring taken at the step's end: 1 implicit Euler, 0 the spring at the step's start.
  const double spring_at_end = pp.contact.normal == NormalContact::Implicit ? 1.0 : 0.0;
  d.impulse = 0;
  // Rows: per contact point its normal (implicit contact) and tangential x, y (with friction), then the sliders
  // near a stop. A stop that the solve's other impulses push past is added and the whole d.problem solved again
  // from the unconstrained velocities, so that no d.impulse (least of all the compliant normal one) is applied
  // twice.
  //
  // A contact row is a unit force along a world axis e at the contact point, offset r from the shell's origin.
  // It acts on the shell's six speeds only, as the spatial row [(r x e)^T, e^T] (moment about the origin,
  // force). The shell is the root of the tree on six degrees of freedom, so M^-1 restricted to its speeds is
  // the inverse of its articulated-body inertia P (the first solve of the articulated-body algorithm), and the
  // contact block of W = J M^-1 J^T is J P^-1 J^T: one 6x6 Cholesky factorisation instead of an O(n) M^-1
  // solve per row. Only a stop row needs its d.column M^-1 e_i. The impulses' effect on all speeds is one M^-1
  // solve of J^T d.lambda when a stop is in the d.problem, and the closed form of addShellResponse otherwise.
  using ContactRows = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor, 3 * kMaxContacts, 6>;
  ContactRows J(3 * kMaxContacts, 6);
  int contact_rows = 0;
  // The contact blocks go first in d.problem.blocks, the same in every pass; each pass appends its stop blocks.
  d.problem.num_blocks = 0;
  for (int c = 0; c < d.num_contacts; ++c) {
    const PointRows at =
        addContactRows(J, contact_rows, d.contacts[c].offset, normal_rows, pp.contact.friction > 0, true);
    if (at.normal >= 0) {
      // The spring-damper as a row: the d.impulse d.lambda = d.h (k (d - theta d.h v+) - c v+) makes
      // v+ + d.lambda / (d.h (theta k d.h + c)) = k d / (theta k d.h + c), a compliant constraint row. theta = 1 is
      // implicit Euler (ODE's ERP/CFM), whose row holds a damper theta k d.h of the step's own; theta = 0 takes the
      // spring at the step's start (semi_implicit) and leaves the damper c alone.
      const double kc = spring_at_end * pp.contact.stiffness * dt + pp.contact.damping;
      ImpulseBlock normal{ImpulseBlock::Kind::Normal, at.normal, 0.0, pp.contact.stiffness * d.contacts[c].depth / kc};
      normal.compliance = 1.0 / (dt * kc);
      d.problem.blocks[d.problem.num_blocks++] = normal;
    }
    if (at.tangential >= 0) {
      ImpulseBlock friction{ImpulseBlock::Kind::Friction, at.tangential,
                            pp.contact.friction * d.contacts[c].normal * dt, 0.0};
      friction.normal_row = at.normal;
      friction.mu = pp.contact.friction;
      // Force-dependent slip: v + (slip / d.h) d.lambda = 0, i.e. the point slides at slip x the force d.lambda / d.h
      // (the row of implicit Euler; the trapezoidal rule's below, once W is known).
      friction.compliance = pp.contact.slip / dt;
      d.problem.blocks[d.problem.num_blocks++] = friction;
    }
  }
  J.conservativeResize(contact_rows, 6);
  const int contact_blocks = d.problem.num_blocks;

  // P^-1 J^T, from Simbody's articulated-body inertia of the shell.
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 3 * kMaxContacts> X(6, contact_rows);
  if (contact_rows > 0) {
    factorShellInertia(d);
    for (int r = 0; r < contact_rows; ++r) {
      X.col(r) = d.shell_abi.solve(Eigen::Matrix<double, 6, 1>(J.row(r).transpose()));
    }
    // The spring taken at the step's start is stable while d.h omega < 2, omega^2 = k / m for the point's effective
    // mass m = 1 / W_nn on the shell's articulated inertia (the lightest the point can be).
    for (int k = 0; k < contact_blocks && pp.contact.normal == NormalContact::SemiImplicit; ++k) {
      const ImpulseBlock& b = d.problem.blocks[k];
      if (b.kind != ImpulseBlock::Kind::Normal) continue;
      const double w_nn = J.row(b.row).dot(X.col(b.row));
      const double h_omega = dt * std::sqrt(pp.contact.stiffness * w_nn);
      if (!(h_omega < 2.0)) {
        std::ostringstream what;
        what.precision(3);
        what << "physics.contact.normal = semi_implicit is unstable at t = " << d.time
             << " s: dt sqrt(k/m) = " << h_omega << " >= 2 for physics.contact.stiffness " << pp.contact.stiffness
             << " N/m on an effective mass of " << 1.0 / w_nn
             << " kg; use a smaller physics.dt or the implicit contact";
        throw SimulationError(d.time, "contact", what.str());
      }
    }
  }
  // The slip's trapezoidal rule (SlipRule::Trapezoidal): the viscous law on v_theta = theta v+ + (1 - theta) v~,
  // v~ the velocity the kick starts from (the d.state's), is the row v+ + (slip / (theta d.h)) d.lambda = -(1 - theta)
  // / theta v~. theta = max(1/2, 1 - tau / d.h) for the slip's relaxation d.time tau = slip / W_t on the block's
  // effective mass 1 / W_t (the mean of its two diagonal entries of W): the trapezoidal rule where the step resolves
  // the relaxation, and nearer implicit Euler (theta 1, the row above) where it does not, so that the rule alone
  // never reverses the slip velocity (its factor per step, (1 - (1 - theta) d.h / tau) / (1 + theta d.h / tau), stays
  // >= 0). slip_carry[k] is block k's (1 - theta) / theta.
  std::array<double, kMaxImpulseRows> slip_carry{};
  if (contact_rows > 0 && pp.contact.slip > 0.0 && pp.contact.slip_rule == SlipRule::Trapezoidal) {
    for (int k = 0; k < contact_blocks; ++k) {
      ImpulseBlock& b = d.problem.blocks[k];
      if (b.kind != ImpulseBlock::Kind::Friction) continue;
      const double w_t = 0.5 * (J.row(b.row).dot(X.col(b.row)) + J.row(b.row + 1).dot(X.col(b.row + 1)));
      const double theta = std::max(0.5, 1.0 - pp.contact.slip / (w_t * dt));
      b.compliance = pp.contact.slip / (theta * dt);
      slip_carry[k] = (1.0 - theta) / theta;
    }
  }
  const Eigen::Matrix<double, 6, 1> V_start = shellSpeeds(d.state.getU());
  d.u_free = d.u_star;
  const Eigen::Matrix<double, 6, 1> V_free = shellSpeeds(d.u_free);
  std::array<int, kMaxSliders> forced{};  // +1 / -1: the upper / lower stop was pushed past in a pass
  for (int pass = 0; pass < 3; ++pass) {
    if (pass > 0) d.u_star = d.u_free;
    d.problem.num_blocks = contact_blocks;
    int rows = contact_rows;
    std::array<int, kMaxSliders> slider_row{-1, -1, -1};
    for (int i = 0; i < num_sliders; ++i) {
      const double qi = sliderQ(d, i);
      // Every pass starts from the same d.u_free, so it takes the stops of the first pass (within 1 mm) and adds
      // those that an earlier pass pushed past.
      const double predicted = qi + dt * d.u_free[slider_u[i]];
      if (forced[i] == 0 && std::abs(predicted) < stop - 1e-3) continue;
      const bool upper = forced[i] != 0 ? forced[i] > 0 : predicted > 0;
      const double target = ((upper ? stop : -stop) - qi) / dt;
      // Stops that meet at the centre (robot.range 0) weld the mass there: one two-sided row.
      const ImpulseBlock::Kind kind = stop <= 0.0 ? ImpulseBlock::Kind::Equality
                                      : upper     ? ImpulseBlock::Kind::UpperLimit
                                                  : ImpulseBlock::Kind::LowerLimit;
      d.problem.blocks[d.problem.num_blocks++] = ImpulseBlock{kind, rows, 0.0, target};
      d.column = 0;
      d.column[slider_u[i]] = 1;
      matter.multiplyByMInv(d.state, d.column, d.columns[rows]);
      slider_row[i] = rows;
      ++rows;
    }
    if (rows == 0) break;

    // W = J M^-1 J^T and v* = J u*.
    d.problem.W.resize(rows, rows);
    d.problem.v.resize(rows);
    if (contact_rows > 0) {
      d.problem.W.topLeftCorner(contact_rows, contact_rows) = J * X;
      d.problem.v.head(contact_rows) = J * V_free;
      for (int k = 0; k < contact_blocks; ++k) {
        if (slip_carry[k] == 0.0) continue;
        const int r = d.problem.blocks[k].row;
        d.problem.v.segment<2>(r) += slip_carry[k] * (J.middleRows<2>(r) * V_start);
      }
    }
    for (int b = contact_rows; b < rows; ++b) {
      const Vector& col = d.columns[b];
      if (contact_rows > 0) {
        const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3 * kMaxContacts, 1> w = J * shellSpeeds(col);
        d.problem.W.block(0, b, contact_rows, 1) = w;
        d.problem.W.block(b, 0, 1, contact_rows) = w.transpose();
      }
      int r = contact_rows;
      for (int i = 0; i < num_sliders; ++i) {
        if (slider_row[i] >= 0) d.problem.W(r++, b) = col[slider_u[i]];
      }
    }
    for (int i = 0; i < num_sliders; ++i) {
      if (slider_row[i] >= 0) d.problem.v[slider_row[i]] = d.u_free[slider_u[i]];
    }
    d.problem.W = 0.5 * (d.problem.W + d.problem.W.transpose()).eval();
    const ImpulseSolve solve = gso::physics::solveImpulses(d.problem, d.lambda);
    d.step_sweeps += solve.sweeps;
    d.step_converged = d.step_converged && solve.converged;

    // u+ = u* + M^-1 J^T d.lambda; d.impulse = J^T d.lambda.
    d.impulse = 0;
    bool any = false, any_stop = false;
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3 * kMaxContacts, 1> contact_lambda(contact_rows);
    for (int r = 0; r < contact_rows; ++r) {
      const double l = d.lambda[r];
      contact_lambda[r] = l;
      if (l == 0.0) continue;
      any = true;
      for (int k = 0; k < 3; ++k) {
        d.impulse[shell_w + k] += l * J(r, k);
        d.impulse[shell_v + k] += l * J(r, 3 + k);
      }
    }
    for (int i = 0; i < num_sliders; ++i) {
      if (slider_row[i] < 0 || d.lambda[slider_row[i]] == 0.0) continue;
      any = any_stop = true;
      d.impulse[slider_u[i]] += d.lambda[slider_row[i]];
    }
    if (any_stop) {
      matter.multiplyByMInv(d.state, d.impulse, d.column);
      for (int k = 0; k < d.u_star.size(); ++k) d.u_star[k] += d.column[k];
    } else if (any) {
      addShellResponse(d, X * contact_lambda, d.u_star);
    }
    // A stop that was not in the d.problem may have been pushed past by the other impulses: add it and redo.
    bool violated = false;
    for (int i = 0; i < num_sliders; ++i) {
      if (slider_row[i] >= 0) continue;
      const double predicted = sliderQ(d, i) + dt * d.u_star[slider_u[i]];
      if (std::abs(predicted) > stop) {
        forced[i] = predicted > 0 ? 1 : -1;
        violated = true;
      }
    }
    if (!violated) break;
  }
  observeContacts(d, J, contact_blocks, slip_carry, V_start);
}

// What the step's contact did, from the impulses just solved and the velocities they left (u_star). A slipping
// point's velocity is the one its force acts on, v_theta of the slip's rule (solveImpulses), so that the slip speed is
// slip x the force inside the cone and the slip power the viscous law's dissipation, slip x |F|^2.
template <typename Rows>
void RobotModel::Impl::observeContacts(RobotData& d, const Rows& J, int contact_blocks,
                                       const std::array<double, kMaxImpulseRows>& slip_carry,
                                       const Eigen::Matrix<double, 6, 1>& V_start) const {
  ContactObservation& o = d.contact_state;
  o = ContactObservation{};
  o.points = d.num_contacts;
  for (int c = 0; c < d.num_contacts; ++c) o.max_depth = std::max(o.max_depth, d.contacts[c].depth);
  const Eigen::Matrix<double, 6, 1> V = shellSpeeds(d.u_star);
  if (pp.contact.normal == NormalContact::Explicit) {
    for (int c = 0; c < d.num_contacts; ++c) o.normal_force += d.contacts[c].normal;
  }
  for (int k = 0; k < contact_blocks; ++k) {
    const ImpulseBlock& b = d.problem.blocks[k];
    if (b.kind == ImpulseBlock::Kind::Normal) {
      o.normal_force += d.lambda[b.row] / d.h;
      continue;
    }
    const Eigen::Vector2d force = d.lambda.segment<2>(b.row) / d.h;
    Eigen::Vector2d v(J.row(b.row).dot(V), J.row(b.row + 1).dot(V));
    if (slip_carry[k] != 0.0) {
      v = (v + slip_carry[k] * Eigen::Vector2d(J.row(b.row).dot(V_start), J.row(b.row + 1).dot(V_start))) /
          (1.0 + slip_carry[k]);
    }
    o.friction_force[0] += force[0];
    o.friction_force[1] += force[1];
    o.slip_speed = std::max(o.slip_speed, v.norm());
    o.slip_power -= force.dot(v);
    const double bound = b.normal_row >= 0 ? b.mu * d.lambda[b.normal_row] : b.bound;
    if (bound > 0.0 && d.lambda.segment<2>(b.row).norm() >= (1.0 - 1e-9) * bound) o.sliding = true;
  }
}

void RobotModel::Impl::integratePositions(RobotData& d) const {
  d.state.updU() = d.u_star;
  drift(d, d.u_star);
}

// q += h N(q) u, the quaternion renormalised.
void RobotModel::Impl::drift(RobotData& d, const Vector& u) const {
  matter.multiplyByN(d.state, false, u, d.qdot);
  Vector& q_vector = d.state.updQ();
  const int nq = q_vector.size();
  double* q = elements(q_vector);
  const double* rate = elements(d.qdot);
  for (int k = 0; k < nq; ++k) q[k] += d.h * rate[k];
  const int k0 = first_quaternion_q;
  const double norm = std::sqrt(q[k0] * q[k0] + q[k0 + 1] * q[k0 + 1] + q[k0 + 2] * q[k0 + 2] + q[k0 + 3] * q[k0 + 3]);
  for (int k = 0; k < 4; ++k) q[k0 + k] /= norm;
}

void RobotModel::Impl::checkFinite(const RobotData& d) const {
  const Vector& q = d.state.getQ();
  const Vector& u = d.state.getU();
  for (int k = 0; k < q.size(); ++k) {
    if (!std::isfinite(q[k])) {
      throw SimulationError(d.time, "position",
                            "simulation diverged at t = " + std::to_string(d.time) + " s: d.generalized coordinate q[" +
                                std::to_string(k) + "] is not finite");
    }
  }
  for (int k = 0; k < u.size(); ++k) {
    if (!std::isfinite(u[k])) {
      throw SimulationError(d.time, "velocity",
                            "simulation diverged at t = " + std::to_string(d.time) + " s: d.generalized speed u[" +
                                std::to_string(k) + "] is not finite");
    }
  }
}

double RobotModel::Impl::potentialEnergy(const RobotData& d) const {
  double e = 0.0;
  for (MobilizedBodyIndex b(1); b < matter.getNumBodies(); ++b) {
    e += body_mass[b] * pp.gravity * matter.getMobilizedBody(b).getBodyOriginLocation(d.state)[2];
  }
  std::array<Vec3, kMaxContacts> points;
  const int candidates = contactCandidates(d, points);
  for (int c = 0; c < candidates; ++c) {
    const double depth = -points[c][2];
    if (depth > 0) e += 0.5 * pp.contact.stiffness * depth * depth;
  }
  return e;
}

int Robot::numSensors() const { return impl_->model.def.numSensors(); }
const RobotDefinition& Robot::definition() const { return impl_->model.def; }
int Robot::numMotors() const { return impl_->model.num_sliders; }
double Robot::dt() const { return impl_->model.pp.dt; }
void Robot::setMotors(const double* y) {
  // targets[] are in Simbody's slider coordinate q_i, the mass's offset from the centre along body axis i (the servo
  // law is odd in the error and the speed, so driving q_i to d y travel is driving the original's coordinate).
  const RobotModel::Impl& model = impl_->model;
  const double d = model.def.motor_direction;
  for (int i = 0; i < model.num_sliders; ++i) impl_->data.targets[i] = d * std::clamp(y[i], -1.0, 1.0) * model.travel;
}

void RobotModel::Impl::substep(RobotData& d) const {
  applyForces(d);
  system.realize(d.state, Stage::Dynamics);
  matter.calcAccelerationIgnoringConstraints(d.state, d.mobility_forces, d.body_forces, d.udot, d.body_accelerations);
  const Vector& u = d.state.getU();
  for (int k = 0; k < u.size(); ++k) d.u_star[k] = u[k] + d.h * d.udot[k];
  solveImpulses(d);
  integratePositions(d);
  checkFinite(d);
  system.realize(d.state, Stage::Velocity);
}

// The momentum scheme's rate g of the generalized momentum p = M u apart from the applied forces and the
// coupling terms it takes exactly over the drift (momentumStep). d/dt (M u) = f + dM/dt u - c(q, u); with
// p = sum_b J_b^T h_b over the bodies b (h_b their angular momentum about their centre of mass and their linear
// momentum, J_b their Jacobians) and Newton-Euler for each body, dM/dt u - c = sum_b dJ_b/dt^T h_b. For the shell
// on Translation + Ball with the masses on sliders through its centre (each body's centre of mass at its origin;
// r_i = q_i a_i from the shell's centre along the world axis a_i):
//   translation speeds: their Jacobian columns are constant: 0;
//   rotation speeds: sum_i m_i dr_i/dt x v_shell = dr_G/dt x P (r_G the offset of the centre of mass G from the
//     shell's centre, P the linear momentum): the angular momentum about the moving centre changes because G moves
//     relative to it. momentumStep takes this exactly over the drift (transportMomentum), so g holds 0 here;
//   slider i: m_i (omega x a_i) . (v_shell + omega x r_i + qdot_i a_i) = m_i (omega x a_i) . v_shell (the rate of
//     the coupling m_i a_i . v_shell in p_i, which momentumStep also takes exactly over the drift) plus
//     m_i q_i |omega x a_i|^2, the centrifugal force, which is what g holds.
void RobotModel::Impl::calcMomentumForce(const RobotData& d, Vector& g) const {
  g = 0;
  const Vec3 w = shellAngularVelocity(d);
  const Rotation& R = shell.getBodyRotation(d.state);
  for (int i = 0; i < num_sliders; ++i) {
    g[slider_u[i]] = def.mass * sliderQ(d, i) * cross(w, sliderAxis(R, i)).normSqr();
  }
}

// r_G: the offset of the robot's centre of mass from the shell's centre, ground frame (valid at Stage::Position).
Vec3 RobotModel::Impl::centreOfMassOffset(const RobotData& d) const {
  Vec3 sum(0);
  const Rotation& R = shell.getBodyRotation(d.state);
  for (int i = 0; i < num_sliders; ++i) sum += def.mass * sliderQ(d, i) * sliderAxis(R, i);
  return sum / total_mass;
}

// The velocities u at the current (drifted) positions that carry the step's momentum p = `momentum` there.
// Over a force-free drift the linear momentum P and the angular momentum about the centre of mass, H_G, stay
// exactly what they were (the servo and the slider constraints are internal), whatever the masses do. The shell's
// rotation rows of p are the angular momentum about the shell's centre, H_c = H_G + r_G x P, so at the new
// positions they are H_c + (r_G+ - r_G) x P; its translation rows are P. The sliders' rows are carried as
// M(q+) u: each mass keeps its velocity along its slider, which takes the coupling m_i a_i . v_shell exactly over
// the turn of the axis a_i. With those rows, u = u_now + M(q+)^-1 (p~ - M(q+) u_now) acts through the shell's
// speeds alone, in closed form (addShellResponse). `shift`, if given, receives the change of the shell's rows
// of p, (r_G+ - r_G) x P and 0.
void RobotModel::Impl::transportMomentum(RobotData& d, const Vec3& offset_before, Vector& u,
                                         Eigen::Matrix<double, 6, 1>* shift) const {
  const Vec3 P(d.momentum[shell_v], d.momentum[shell_v + 1], d.momentum[shell_v + 2]);
  const Vec3 dH = cross(centreOfMassOffset(d) - offset_before, P);
  u = d.state.getU();
  matter.multiplyByM(d.state, u, d.column);
  factorShellInertia(d);
  Eigen::Matrix<double, 6, 1> dp;
  for (int k = 0; k < 3; ++k) {
    dp[k] = d.momentum[shell_w + k] + dH[k] - d.column[shell_w + k];
    dp[3 + k] = d.momentum[shell_v + k] - d.column[shell_v + k];
  }
  addShellResponse(d, d.shell_abi.solve(dp), u);
  if (shift) *shift << dH[0], dH[1], dH[2], 0, 0, 0;
}

// u := the velocity nearest to u in the kinetic metric M(q) that keeps the constraints which hold at q as
// equalities: a slider on its stop (within 1 um) stays there, and a touching contact point does not move
// (normal: the implicit contact; tangential: with friction, without force-dependent slip, and unless the last
// step slid at the Coulomb bound). Only the momentum step's predictor uses it (momentumStep): the angular
// velocity a step ends with is that of the constrained motion, and this is its estimate before the forces.
void RobotModel::Impl::projectOntoConstraints(RobotData& d, Vector& u) const {
  // Rows: each touching point's tangential x, y (no slip) and normal, as the spatial rows [(r x e)^T, e^T] on the
  // shell's speeds (a unit force e at the offset r), then each slider on its stop. As in solveImpulses, the
  // contact rows' M^-1 J^T is P^-1 J^T from the shell's articulated-body inertia, and only a stop row needs an
  // O(n) M^-1 solve.
  constexpr int kMaxContactRows = 3 * kMaxContacts;
  Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor, kMaxContactRows, 6> J(kMaxContactRows, 6);
  int contact_rows = 0;
  const bool tangential = pp.contact.friction > 0.0 && pp.contact.slip == 0.0 && !d.contact_state.sliding;
  const bool normal = pp.contact.normal != NormalContact::Explicit;
  std::array<Vec3, kMaxContacts> points;
  const int candidates = contactCandidates(d, points);
  const Vec3 centre = shell.getBodyOriginLocation(d.state);
  for (int c = 0; c < candidates; ++c) {
    if (points[c][2] >= 0.0) continue;
    addContactRows(J, contact_rows, points[c] - centre, normal, tangential, false);
  }
  J.conservativeResize(contact_rows, 6);
  std::array<int, kMaxSliders> stopped{};
  int stop_rows = 0;
  for (int i = 0; i < num_sliders; ++i) {
    if (stop > 0.0 && std::abs(sliderQ(d, i)) < stop - 1e-6) continue;
    d.column = 0;
    d.column[slider_u[i]] = 1;
    matter.multiplyByMInv(d.state, d.column, d.projection_columns[stop_rows]);
    stopped[stop_rows++] = i;
  }
  const int n = contact_rows + stop_rows;
  if (n == 0) return;
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMaxContactRows> X(6, contact_rows);
  if (contact_rows > 0) {
    factorShellInertia(d);
    X = d.shell_abi.solve(J.transpose());
  }
  constexpr int kMaxRows = kMaxContactRows + kMaxSliders;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxRows, kMaxRows> W(n, n);
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRows, 1> rhs(n);
  W.topLeftCorner(contact_rows, contact_rows) = J * X;
  rhs.head(contact_rows) = -(J * shellSpeeds(u));
  for (int b = 0; b < stop_rows; ++b) {
    const Vector& col = d.projection_columns[b];
    const int row = contact_rows + b;
    if (contact_rows > 0) {
      W.block(0, row, contact_rows, 1) = J * shellSpeeds(col);
      W.block(row, 0, 1, contact_rows) = W.block(0, row, contact_rows, 1).transpose();
    }
    for (int a = 0; a < stop_rows; ++a) W(contact_rows + a, row) = col[slider_u[stopped[a]]];
    rhs[row] = -u[slider_u[stopped[b]]];
  }
  // W is positive semi-definite; the Barrel's two rims give dependent rows. A regularisation far below W's scale
  // picks the least-norm impulses among those that satisfy the rows.
  W = 0.5 * (W + W.transpose()).eval();
  W.diagonal().array() += 1e-12 * W.diagonal().cwiseAbs().maxCoeff();
  const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxRows, 1> mu = W.ldlt().solve(rhs);
  if (contact_rows > 0) addShellResponse(d, X * mu.head(contact_rows), u);
  for (int b = 0; b < stop_rows; ++b) {
    const Vector& col = d.projection_columns[b];
    const double m = mu[contact_rows + b];
    for (int k = 0; k < u.size(); ++k) u[k] += m * col[k];
  }
}

// One step of the momentum scheme (PhysicsParams::Integrator::Momentum): symplectic Euler's "drift, then kick"
// ordering on the generalized momentum p = M u, with the drift's rotation taken at the step's mean angular
// velocity. Entered and left with the state realised through Stage::Position.
//   predictor: q1 = q + dt N(q) u; u1 = the velocities carrying p at q1 (transportMomentum), on the constraints
//              holding there (projectOntoConstraints)
//   drift:     q+ = q + dt N(q) u with the shell's angular velocity (w + w1) / 2 in place of w
//   transport: u~ = the velocities carrying p at q+; g as calcMomentumForce holds it
//   kick:      u* = u~ + dt M(q+)^-1 (f(q+, u~) + g(q+, u~))  (applied forces, servo, the sliders' centrifugal force)
//   impulses at q+ give u+ (contacts, friction, stops; solveImpulses)
// The transport keeps the linear momentum and the angular momentum about the centre of mass exactly over the
// drift, so that a freely moving robot keeps both to round-off whatever its masses do, and a spin about the
// vertical exchanged with moving masses keeps its momentum. The rotation at the mean angular velocity makes the
// drift of the orientation second order: with the angular velocity of the step's start (the drift's first form)
// a tumbling or rocking robot gained or lost energy in proportion to the step (a freely tumbling one at 5 rad/s
// lost 73 % in 60 s at dt 0.01, the rocking Sphere of docs/model.md §4 gained), and with it neither does; the
// predictor's angular velocity is that of the constrained motion (a mass on its stop turns with the shell, a
// rolling shell keeps its contact point still), as the step's own will be (docs/model.md §4).
void RobotModel::Impl::momentumStep(RobotData& d) const {
  // p = M(q) u is what the last step left: M u+ = (the kick's right-hand side) + J^T d.lambda.
  if (!d.momentum_key.matches(d.state, true)) matter.multiplyByM(d.state, d.state.getU(), d.momentum);
  d.u_start = d.state.getU();
  const Vec3 offset = centreOfMassOffset(d);
  const int k0 = first_quaternion_q;
  const Vec4 quaternion(d.state.getQ()[k0], d.state.getQ()[k0 + 1], d.state.getQ()[k0 + 2], d.state.getQ()[k0 + 3]);
  drift(d, d.u_start);
  Vec4 quaternion_rate(d.qdot[k0], d.qdot[k0 + 1], d.qdot[k0 + 2], d.qdot[k0 + 3]);
  system.realize(d.state, Stage::Position);
  transportMomentum(d, offset, d.u_predicted, nullptr);
  projectOntoConstraints(d, d.u_predicted);
  // The same drift with the mean angular velocity: only the orientation differs (N(q) is linear in the speeds).
  const Vec3 dw = 0.5 * (Vec3(d.u_predicted[shell_w], d.u_predicted[shell_w + 1], d.u_predicted[shell_w + 2]) -
                         Vec3(d.u_start[shell_w], d.u_start[shell_w + 1], d.u_start[shell_w + 2]));
  quaternion_rate += Rotation::calcUnnormalizedNForQuaternion(quaternion) * dw;
  const Vec4 q_new = (quaternion + d.h * quaternion_rate).normalize();
  Vector& q = d.state.updQ();
  for (int k = 0; k < 4; ++k) q[k0 + k] = q_new[k];
  system.realize(d.state, Stage::Position);
  Eigen::Matrix<double, 6, 1> shift;
  transportMomentum(d, offset, d.u_free, &shift);
  for (int k = 0; k < 3; ++k) d.momentum[shell_w + k] += shift[k];
  d.state.updU() = d.u_free;
  stepServos(d);
  applyForces(d);
  calcMomentumForce(d, d.momentum_force);
  matter.multiplyBySystemJacobianTranspose(d.state, d.body_forces, d.generalized);
  const int nu = d.generalized.size();
  {
    double* f = elements(d.generalized);
    const double* mobility = elements(d.mobility_forces);
    const double* coupling = elements(d.momentum_force);
    for (int k = 0; k < nu; ++k) f[k] = d.h * (f[k] + mobility[k] + coupling[k]);
  }
  matter.multiplyByMInv(d.state, d.generalized, d.u_star);
  {
    double* u = elements(d.u_star);
    const double* free = elements(d.u_free);
    for (int k = 0; k < nu; ++k) u[k] += free[k];
  }
  solveImpulses(d);
  d.state.updU() = d.u_star;
  {
    double* p = elements(d.momentum);
    const double* f = elements(d.generalized);
    const double* j = elements(d.impulse);
    for (int k = 0; k < nu; ++k) p[k] += f[k] + j[k];
  }
  d.momentum_key.set(d.state, true);
  checkFinite(d);
}

// The servo forces from the sliders' positions and speeds, held over the physics step.
void RobotModel::Impl::stepServos(RobotData& d) const {
  for (int i = 0; i < num_sliders; ++i) {
    d.servo_force[i] = d.servos[i].step(d.targets[i], sliderQ(d, i), d.state.getU()[slider_u[i]]);
  }
}

void Robot::step() {
  const RobotModel::Impl& model = impl_->model;
  RobotData& d = impl_->data;
  // The time is kept here, not in the Simbody state: no force depends on it, and changing the state's time
  // would invalidate every cached stage, so that each step would realise its positions and velocities twice.
  d.time = static_cast<double>(d.step_count + 1) * model.pp.dt;
  d.h = model.pp.dt;
  d.step_sweeps = 0;
  d.step_converged = true;
  if (model.pp.integrator == Integrator::Momentum) {
    model.momentumStep(d);  // leaves the state at Stage::Position: observe() realises the velocities when asked
  } else {
    model.stepServos(d);  // held over the whole physics step
    // The velocity scheme's explicit treatment of the velocity-dependent forces loses stability when the shell
    // turns by a sizeable angle per step (a fast pirouette pumped energy into a run at |w| ~ 40 rad/s, 0.4 rad
    // per 0.01-s step). Its step is therefore split so that no substep turns the shell by more than
    // physics.max_rotation_per_step. The split depends only on the state, so runs stay deterministic.
    const double w = model.shell.getBodyAngularVelocity(d.state).norm();
    const int substeps =
        std::clamp(static_cast<int>(std::ceil(w * model.pp.dt / model.pp.max_rotation_per_step)), 1, 1000);
    d.h = model.pp.dt / substeps;
    for (int k = 0; k < substeps; ++k) model.substep(d);
  }
  d.contact_state.solver_sweeps = d.step_sweeps;
  d.contact_state.solver_converged = d.step_converged;
  if (++d.step_count % 16 == 0) {
    model.system.realize(d.state, Stage::Velocity);
    const double e = model.system.calcKineticEnergy(d.state) + model.potentialEnergy(d);
    if (!(e < model.pp.max_energy)) {
      throw SimulationError(d.time, "energy",
                            "simulation diverged at t = " + std::to_string(d.time) + " s: mechanical energy " +
                                std::to_string(e) +
                                " J exceeds physics.max_energy = " + std::to_string(model.pp.max_energy) + " J");
    }
  }
}

void Robot::sensors(double* x) const {
  const Rotation& R = impl_->model.shell.getBodyRotation(impl_->data.state);
  const std::vector<int>& axes = impl_->model.def.sensor_axes;
  for (size_t i = 0; i < axes.size(); ++i) x[i] = R[2][axes[i]];
}

const ContactObservation& Robot::contact() const { return impl_->data.contact_state; }

Observation Robot::observe() const {
  const RobotModel::Impl& model = impl_->model;
  const RobotData& d = impl_->data;
  model.system.realize(d.state, Stage::Velocity);  // the cache is mutable; a no-op when already realised
  Observation o;
  o.time = d.time;
  const Transform& X = model.shell.getBodyTransform(d.state);
  const Quaternion quat = X.R().convertRotationToQuaternion();
  const Vec3 v = model.shell.getBodyOriginVelocity(d.state);
  const Vec3 w = model.shell.getBodyAngularVelocity(d.state);
  for (int k = 0; k < 3; ++k) {
    o.position[k] = X.p()[k];
    o.velocity[k] = v[k];
    o.omega[k] = w[k];
  }
  for (int k = 0; k < 4; ++k) o.quaternion[k] = quat[k];
  for (int i = 0; i < model.num_sliders; ++i) o.sliders[i] = -model.sliderQ(d, i);  // shell minus mass
  o.contact = d.contact_state;
  o.kinetic_energy = model.system.calcKineticEnergy(d.state);
  o.potential_energy = model.potentialEnergy(d);
  return o;
}

// --- the state as a value

bool ContactObservation::operator==(const ContactObservation& o) const {
  return points == o.points && normal_force == o.normal_force && friction_force == o.friction_force &&
         slip_speed == o.slip_speed && slip_power == o.slip_power && sliding == o.sliding && max_depth == o.max_depth &&
         solver_sweeps == o.solver_sweeps && solver_converged == o.solver_converged;
}

bool RobotState::operator==(const RobotState& o) const {
  return robot == o.robot && q == o.q && u == o.u && servos == o.servos && targets == o.targets &&
         servo_force == o.servo_force && momentum == o.momentum && momentum_valid == o.momentum_valid &&
         contact == o.contact && step_count == o.step_count;
}

std::string RobotState::toBytes() const {
  StateWriter w;
  w.tag(kFormat);
  w.text(robot);
  w.tag("q");
  w.f64s(q);
  w.tag("u");
  w.f64s(u);
  w.tag("servos");
  w.i64(static_cast<long long>(servos.size()));
  for (const ServoState& v : servos) {
    for (const double x :
         {v.integral, v.last_error, v.last_target, v.derivative_target, v.ramp_rate, v.ramp_left, v.last_position})
      w.f64(x);
    w.boolean(v.first);
  }
  w.tag("targets");
  for (int i = 0; i < kMaxSliders; ++i) {
    w.f64(targets[i]);
    w.f64(servo_force[i]);
  }
  w.tag("momentum");
  w.boolean(momentum_valid);
  w.f64s(momentum);
  w.tag("contact");
  w.i64(contact.points);
  for (const double x : {contact.normal_force, contact.friction_force[0], contact.friction_force[1], contact.slip_speed,
                         contact.slip_power, contact.max_depth})
    w.f64(x);
  w.boolean(contact.sliding);
  w.i64(contact.solver_sweeps);
  w.boolean(contact.solver_converged);
  w.tag("steps");
  w.i64(step_count);
  return w.data();
}

RobotState RobotState::fromBytes(std::string_view bytes, const std::string& what) {
  StateReader r(bytes, what);
  RobotState s;
  r.tag(kFormat);
  s.robot = r.text();
  r.tag("q");
  s.q = r.f64s();
  r.tag("u");
  s.u = r.f64s();
  r.tag("servos");
  const long long n = r.i64();
  if (n < 0 || n > kMaxSliders) r.fail("a robot with " + std::to_string(n) + " servos");
  s.servos.resize(static_cast<size_t>(n));
  for (ServoState& v : s.servos) {
    for (double* x : {&v.integral, &v.last_error, &v.last_target, &v.derivative_target, &v.ramp_rate, &v.ramp_left,
                      &v.last_position})
      *x = r.f64();
    v.first = r.boolean();
  }
  r.tag("targets");
  for (int i = 0; i < kMaxSliders; ++i) {
    s.targets[i] = r.f64();
    s.servo_force[i] = r.f64();
  }
  r.tag("momentum");
  s.momentum_valid = r.boolean();
  s.momentum = r.f64s();
  r.tag("contact");
  s.contact.points = static_cast<int>(r.i64());
  for (double* x : {&s.contact.normal_force, &s.contact.friction_force[0], &s.contact.friction_force[1],
                    &s.contact.slip_speed, &s.contact.slip_power, &s.contact.max_depth})
    *x = r.f64();
  s.contact.sliding = r.boolean();
  s.contact.solver_sweeps = static_cast<int>(r.i64());
  s.contact.solver_converged = r.boolean();
  r.tag("steps");
  s.step_count = r.i64();
  r.end();
  return s;
}

RobotState Robot::state() const {
  const RobotModel::Impl& model = impl_->model;
  const RobotData& d = impl_->data;
  RobotState s;
  s.robot = model.def.type;
  const Vector& q = d.state.getQ();
  const Vector& u = d.state.getU();
  s.q.assign(q.size(), 0.0);
  for (int k = 0; k < q.size(); ++k) s.q[k] = q[k];
  s.u.assign(u.size(), 0.0);
  for (int k = 0; k < u.size(); ++k) s.u[k] = u[k];
  for (const Servo& servo : d.servos) s.servos.push_back(servo.state());
  s.targets = d.targets;
  s.servo_force = d.servo_force;
  s.momentum_valid = d.momentum_key.matches(d.state, true);
  if (s.momentum_valid) {
    s.momentum.assign(d.momentum.size(), 0.0);
    for (int k = 0; k < d.momentum.size(); ++k) s.momentum[k] = d.momentum[k];
  }
  s.contact = d.contact_state;
  s.step_count = d.step_count;
  return s;
}

void Robot::check(const RobotState& s) const {
  const RobotModel::Impl& model = impl_->model;
  const RobotData& d = impl_->data;
  const int nq = d.state.getNQ(), nu = d.state.getNU();
  const auto refuse = [&](const std::string& why) {
    throw UserError("a robot state of " + why + " cannot be restored into this " + model.def.type);
  };
  if (s.robot != model.def.type) refuse("a " + (s.robot.empty() ? std::string("nameless robot") : s.robot));
  if (static_cast<int>(s.q.size()) != nq || static_cast<int>(s.u.size()) != nu ||
      static_cast<int>(s.servos.size()) != model.num_sliders ||
      (s.momentum_valid && static_cast<int>(s.momentum.size()) != nu)) {
    refuse("another shape (" + std::to_string(s.q.size()) + " coordinates, " + std::to_string(s.u.size()) +
           " speeds, " + std::to_string(s.servos.size()) + " servos; this one has " + std::to_string(nq) + ", " +
           std::to_string(nu) + ", " + std::to_string(model.num_sliders) + ")");
  }
  if (s.step_count < 0) refuse("a negative step count");
}

void Robot::restore(const RobotState& s) {
  check(s);
  const RobotModel::Impl& model = impl_->model;
  RobotData& d = impl_->data;
  const int nq = d.state.getNQ(), nu = d.state.getNU();
  Vector& q = d.state.updQ();
  for (int k = 0; k < nq; ++k) q[k] = s.q[k];
  Vector& u = d.state.updU();
  for (int k = 0; k < nu; ++k) u[k] = s.u[k];
  for (int i = 0; i < model.num_sliders; ++i) d.servos[i].restore(s.servos[i]);
  d.targets = s.targets;
  d.servo_force = s.servo_force;
  if (s.momentum_valid) {
    for (int k = 0; k < nu; ++k) d.momentum[k] = s.momentum[k];
    d.momentum_key.set(d.state, true);
  } else {
    d.momentum_key.clear();
  }
  d.contact_state = s.contact;
  d.step_count = s.step_count;
  d.time = static_cast<double>(d.step_count) * model.pp.dt;
  model.system.realize(d.state, Stage::Velocity);
}

double RobotProbe::stopPosition() const { return robot_.impl_->model.stop; }

void RobotProbe::setShellVelocity(const std::array<double, 3>& v, const std::array<double, 3>& omega) {
  const auto& model = robot_.impl_->model;  // RobotModel::Impl, private to RobotModel
  RobotData& d = robot_.impl_->data;
  model.shell.setUToFitAngularVelocity(d.state, Vec3(omega[0], omega[1], omega[2]));
  model.carrier.setUToFitLinearVelocity(d.state, Vec3(v[0], v[1], v[2]));
  model.system.realize(d.state, Stage::Velocity);
}

void RobotProbe::setSliders(const std::vector<double>& q, const std::vector<double>& u) {
  const auto& model = robot_.impl_->model;  // RobotModel::Impl, private to RobotModel
  RobotData& d = robot_.impl_->data;
  // As Observation::sliders counts them: shell minus mass, Simbody's q and u with the opposite sign.
  for (int i = 0; i < model.num_sliders && i < static_cast<int>(q.size()); ++i)
    model.sliders[i].setOneQ(d.state, 0, -q[i]);
  for (int i = 0; i < model.num_sliders && i < static_cast<int>(u.size()); ++i)
    model.sliders[i].setOneU(d.state, 0, -u[i]);
  model.system.realize(d.state, Stage::Velocity);
}

void RobotProbe::setShellPosition(const std::array<double, 3>& p) {
  const auto& model = robot_.impl_->model;  // RobotModel::Impl, private to RobotModel
  RobotData& d = robot_.impl_->data;
  model.carrier.setQToFitTranslation(d.state, Vec3(p[0], p[1], p[2]));
  model.system.realize(d.state, Stage::Velocity);
}

void RobotProbe::setShellOrientation(const std::array<double, 4>& q) {
  const auto& model = robot_.impl_->model;  // RobotModel::Impl, private to RobotModel
  RobotData& d = robot_.impl_->data;
  model.shell.setQToFitRotation(d.state, Rotation(Quaternion(q[0], q[1], q[2], q[3])));
  model.system.realize(d.state, Stage::Velocity);
}

}  // namespace gso::physics
