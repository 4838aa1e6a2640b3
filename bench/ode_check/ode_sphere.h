// The April-2007 Sphere in ODE 0.16 (Debian's libode-dev), set up as lpzrobots set it up for the paper's
// experiment (docs/model.md §10: L-exp, L-sphere, L-servo, L-contact, L-sim): dWorldStep at 0.01 s, world ERP
// 0.9 and CFM 1e-4, contact surface layer 1 mm; shell 0.3 kg solid sphere of radius 0.5 m, three 1 kg masses on
// sliders along the body axes (joint CFM 0.001, stops at +-0.195 m with StopERP 0.9, StopCFM 0.1); the foam on
// plastic contact (Slip1|Slip2|SoftERP|SoftCFM|Approx1, mu 1.6, slip 0.11, soft ERP and CFM from the substance
// formula); the April servo F = clip(150 (e + I + 10 (e - e_prev)), +-150), I += 0.05 (e - I), every physics step.
// Each slider joins the shell (ODE's body 1) to its mass (body 2), as the original's SliderJoint(shell, mass) did,
// so that dJointGetSliderPosition is (shell - mass) . axis and a positive target puts the mass on the negative side
// of its axis (docs/model.md §1); `mirrored` joins them the other way round. Written for gso, sharing nothing with
// lpzrobots but its numbers.
// At another step h: the contact as the same spring kp / 0.01 and damper kd (soft ERP h k / (h k + kd), soft CFM
// 1 / (h k + kd)), the servo's leak 1 - 0.95^(h / 0.01) and derivative 10 x 0.01 / h per step, so that the servo
// is the same law in continuous time; the world's and joints' ERP and CFM stay as set.
#pragma once

#include <ode/ode.h>

#include <algorithm>
#include <cmath>

#include "manoeuvres.h"

namespace ode_check {

constexpr double kGravity = 9.81;
constexpr double kShellMass = 0.3, kMass = 1.0, kMassRadius = 1.0 / 14.0, kStop = 0.195;
// osg/substance.cpp of April 2007, foam(0.1) on plastic(0.8).
const double kKp = 100.0 * 0.1 * 2.0 / 2.1;
const double kKd = 10.0 * (1.0 * 2.0 + 0.5 * 0.1) / 2.1;
const double kStiffness = kKp / kDt;  // [N/m] the soft contact's spring at the program's step
constexpr double kSurfaceLayer = 0.001;

class OdeSphere : public Engine {
 public:
  explicit OdeSphere(double dt, bool mirrored = false)
      : dt_(dt),
        soft_erp_(dt * kStiffness / (dt * kStiffness + kKd)),
        soft_cfm_(1.0 / (dt * kStiffness + kKd)),
        leak_(1.0 - std::pow(0.95, dt / kDt)),
        derivative_(10.0 * kDt / dt),
        mirrored_(mirrored) {
    dInitODE2(0);
  }
  ~OdeSphere() override {
    destroy();
    dCloseODE();
  }
  OdeSphere(const OdeSphere&) = delete;
  OdeSphere& operator=(const OdeSphere&) = delete;

  void reset(bool fixed_masses) override {
    destroy();
    fixed_ = fixed_masses;
    world_ = dWorldCreate();
    dWorldSetGravity(world_, 0, 0, -kGravity);
    dWorldSetERP(world_, 0.9);
    dWorldSetCFM(world_, 1e-4);
    dWorldSetContactMaxCorrectingVel(world_, 1000);
    dWorldSetContactSurfaceLayer(world_, kSurfaceLayer);
    dWorldSetAutoDisableFlag(world_, 0);
    space_ = dSimpleSpaceCreate(0);
    contacts_ = dJointGroupCreate(0);
    ground_ = dCreatePlane(space_, 0, 0, 1, 0);
    // At rest at its resting depth: the soft spring k = erp / (dt cfm) carries the weight, plus the surface layer.
    const double z = kRadius - (kShellMass + 3 * kMass) * kGravity / kStiffness - kSurfaceLayer;
    dMass m;
    shell_ = dBodyCreate(world_);
    dMassSetSphereTotal(&m, kShellMass, kRadius);
    dBodySetMass(shell_, &m);
    dBodySetPosition(shell_, 0, 0, z);
    dMatrix3 R;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) R[r * 4 + c] = c < 3 ? rotation_[r * 3 + c] : 0.0;
    }
    dBodySetRotation(shell_, R);
    ball_ = dCreateSphere(space_, kRadius);
    dGeomSetBody(ball_, shell_);
    for (int i = 0; i < 3; ++i) {
      mass_[i] = dBodyCreate(world_);
      dMassSetSphereTotal(&m, kMass, kMassRadius);
      dBodySetMass(mass_[i], &m);
      dBodySetPosition(mass_[i], 0, 0, z);
      dBodySetRotation(mass_[i], R);
      if (fixed_) {
        joint_[i] = dJointCreateFixed(world_, 0);
        dJointAttach(joint_[i], shell_, mass_[i]);
        dJointSetFixed(joint_[i]);
        continue;
      }
      joint_[i] = dJointCreateSlider(world_, 0);
      if (mirrored_) {
        dJointAttach(joint_[i], mass_[i], shell_);
      } else {
        dJointAttach(joint_[i], shell_, mass_[i]);
      }
      // Body axis i in the world (column i of the rotation), which ODE keeps in body 1's frame.
      dJointSetSliderAxis(joint_[i], rotation_[i], rotation_[3 + i], rotation_[6 + i]);
      dJointSetSliderParam(joint_[i], dParamLoStop, -kStop);
      dJointSetSliderParam(joint_[i], dParamHiStop, kStop);
      dJointSetSliderParam(joint_[i], dParamStopERP, 0.9);
      dJointSetSliderParam(joint_[i], dParamStopCFM, 0.1);
      dJointSetSliderParam(joint_[i], dParamCFM, 0.001);
      integral_[i] = 0;
      first_[i] = true;
    }
    targets_ = {0, 0, 0};
  }

  // The orientation the next reset() starts in: a row-major body-to-world matrix (identity unless set).
  void setInitialRotation(const std::array<double, 9>& R) { rotation_ = R; }

  void setRolling(double speed) override {
    for (dBodyID b : {shell_, mass_[0], mass_[1], mass_[2]}) {
      dBodySetLinearVel(b, speed, 0, 0);
      dBodySetAngularVel(b, 0, speed / kRadius, 0);
    }
  }

  void setTargets(const std::array<double, 3>& t) override { targets_ = t; }
  double dt() const override { return dt_; }

  // The paper's sensors: the world z component of each body axis, row 2 of the shell's body-to-world matrix.
  void sensors(double* x) const {
    const dReal* R = dBodyGetRotation(shell_);  // row-major 3x4
    for (int i = 0; i < 3; ++i) x[i] = R[2 * 4 + i];
  }

  StepState step() override {
    if (!fixed_) {
      for (int i = 0; i < 3; ++i) {
        const double e = targets_[i] - dJointGetSliderPosition(joint_[i]);
        if (first_[i]) previous_[i] = e;
        first_[i] = false;
        integral_[i] += leak_ * (1.0 * e - integral_[i]);
        const double force = std::clamp(150.0 * (e + integral_[i] + derivative_ * (e - previous_[i])), -150.0, 150.0);
        previous_[i] = e;
        dJointAddSliderForce(joint_[i], force);
      }
    }
    touching_ = false;
    depth_ = 0.0;
    dSpaceCollide(space_, this, &OdeSphere::nearCallback);
    dWorldStep(world_, dt_);
    dJointGroupEmpty(contacts_);

    StepState s;
    const dReal* v = dBodyGetLinearVel(shell_);
    const dReal* w = dBodyGetAngularVel(shell_);
    const dReal* p = dBodyGetPosition(shell_);
    for (int k = 0; k < 3; ++k) {
      s.velocity[k] = v[k];
      s.omega[k] = w[k];
    }
    s.touching = touching_;
    s.depth = depth_;
    if (touching_) {
      // The shell's material point straight under its centre (where ODE's sphere-plane contact acts).
      const double vx = v[0] - w[1] * kRadius, vy = v[1] + w[0] * kRadius;  // v + w x (-R z)
      s.slip_speed = std::hypot(vx, vy);
      s.slip_power = -(feedback_.f1[0] * vx + feedback_.f1[1] * vy);
    }
    double energy = 0;
    for (dBodyID b : {shell_, mass_[0], mass_[1], mass_[2]}) {
      dMass m;
      dBodyGetMass(b, &m);
      const dReal* bv = dBodyGetLinearVel(b);
      const dReal* bw = dBodyGetAngularVel(b);
      const dReal* R = dBodyGetRotation(b);
      // I in the world frame: R I_body R^T; the rotational energy 1/2 w^T I w.
      double wb[3];
      for (int i = 0; i < 3; ++i) wb[i] = R[0 * 4 + i] * bw[0] + R[1 * 4 + i] * bw[1] + R[2 * 4 + i] * bw[2];
      double rot = 0;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) rot += wb[i] * m.I[i * 4 + j] * wb[j];
      }
      energy += 0.5 * m.mass * (bv[0] * bv[0] + bv[1] * bv[1] + bv[2] * bv[2]) + 0.5 * rot;
      energy += m.mass * kGravity * dBodyGetPosition(b)[2];
    }
    const double depth = kRadius - p[2] - kSurfaceLayer;
    if (depth > 0) energy += 0.5 * kStiffness * depth * depth;
    s.energy = energy;
    return s;
  }

 private:
  static void nearCallback(void* data, dGeomID g1, dGeomID g2) {
    auto* self = static_cast<OdeSphere*>(data);
    dContact c[80];
    const int n = dCollide(g1, g2, 80, &c[0].geom, sizeof(dContact));
    for (int i = 0; i < n; ++i) {
      c[i].surface.mode = dContactSlip1 | dContactSlip2 | dContactSoftERP | dContactSoftCFM | dContactApprox1;
      c[i].surface.mu = 2.0 * 0.8;
      c[i].surface.slip1 = c[i].surface.slip2 = 0.1 + 0.01;
      c[i].surface.soft_erp = self->soft_erp_;
      c[i].surface.soft_cfm = self->soft_cfm_;
      dJointID j = dJointCreateContact(self->world_, self->contacts_, &c[i]);
      dJointAttach(j, self->shell_, nullptr);
      dJointSetFeedback(j, &self->feedback_);
      self->touching_ = true;
      self->depth_ = std::max(self->depth_, static_cast<double>(c[i].geom.depth));
    }
  }

  void destroy() {
    if (!world_) return;
    dJointGroupDestroy(contacts_);
    dSpaceDestroy(space_);
    dWorldDestroy(world_);
    world_ = nullptr;
  }

  const double dt_, soft_erp_, soft_cfm_, leak_, derivative_;
  const bool mirrored_;
  dWorldID world_ = nullptr;
  dSpaceID space_ = nullptr;
  dJointGroupID contacts_ = nullptr;
  dGeomID ground_ = nullptr, ball_ = nullptr;
  dBodyID shell_ = nullptr;
  dBodyID mass_[3] = {};
  dJointID joint_[3] = {};
  dJointFeedback feedback_{};
  bool fixed_ = false, touching_ = false;
  std::array<double, 9> rotation_{1, 0, 0, 0, 1, 0, 0, 0, 1};
  double depth_ = 0.0;  // [m] the deepest contact point found before this step
  std::array<double, 3> targets_{};
  double integral_[3] = {}, previous_[3] = {};
  bool first_[3] = {true, true, true};
};

}  // namespace ode_check
