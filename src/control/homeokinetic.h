// The homeokinetic controller of the paper (Sec. 3, guided by Eq. 12 of Sec. 5), written from the
// equations of the paper and of the authors' InvertMotorNStep as docs/model.md §5 describes it.
// Notation follows the paper: n sensors x, m motors y, controller C (m x n) and h (m), world model
// A (n x m), b (n) and S, model error xi (n), its image in motor space eta (m), time-loop error E.
//
//   Eqs. 1-3   y_t = tanh(C x_t + h)
//   Eq. 5      x_{t+1} = A y_t + [S term] + b + xi_t
//   Eq. 6      delta rule on A, S, b (never scaled by the reward)
//   Eqs. 9-11  gradient descent of C and h on the time-loop error E
//   Eq. 12     the C/h update multiplied by a reward factor
//
// Wherever the paper and the authors' code differ, HomeokineticParams has a named field. The defaults
// are the HEAD code (the only controller code that survives, see docs/model.md §5) with the
// April-2007 sphere experiment's settings (rootE 3, S_D model).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "control/controller.h"
#include "control/params.h"
#include "control/reward.h"
#include "control/rotation.h"
#include "core/rng.h"

namespace gso::control {

// Throws UserError naming the field and value if a parameter is out of range.
void validate(const HomeokineticParams& p);

class Homeokinetic final : public Controller {
 public:
  // num_sensors n >= 1, num_motors m >= 1; rng feeds the b noise (pass a stream split from the run's).
  // Throws UserError for invalid parameters. All storage step() needs is allocated here.
  Homeokinetic(int num_sensors, int num_motors, const HomeokineticParams& params, Rng rng);

  int numSensors() const override { return n_; }
  int numMotors() const override { return m_; }
  // Eqs. 1-3 with the current C and h, then (after the warm-up) the learning of C, h, A, b, S from x_t,
  // y_{t-1} and the history. r is the reward observed since the last step; its factor scales this step's C/h
  // update. t is not used: the controller counts its own steps. No heap allocation.
  void step(double t, const double* x, double r, double* y) override;

  // C_i_j, h_i, A_i_j, b_i, S_i_j or SD_i_j (if any), xi_norm, E, r, reward_factor, and for n = m = 2 or 3
  // phi, phi_u, phi_residual, phi_det (see rotation.h; the 2x2 phi is unwrapped over steps).
  std::vector<ColumnGroup> internalColumns() const override;
  void internals(double* out) const override;
  int numInternals() const;
  // C, h, A, b, S, the histories of x, y and eta, the step count, the averages, phi's tracking and the noise's
  // generator: all step() reads from the steps before.
  std::string state() const override;
  void restore(std::string_view bytes, const std::string& what) override;

  // Eqs. 5-6 on one transition, as step() does after its controller update: xi = x_t - (A y_prev + b + S
  // term), then the delta rule unless xi is an outlier. x_prev, x_prev2, x_prev3 are x_{t-1}, x_{t-2},
  // x_{t-3}; only the S terms read them. Returns false if the update was skipped as an outlier. Public so
  // that the model can be tested in isolation.
  bool learnModel(const double* x_t, const double* y_prev, const double* x_prev, const double* x_prev2,
                  const double* x_prev3);

  const HomeokineticParams& params() const { return params_; }
  const Eigen::MatrixXd& C() const { return C_; }
  const Eigen::VectorXd& h() const { return h_; }
  const Eigen::MatrixXd& A() const { return A_; }
  const Eigen::VectorXd& b() const { return b_; }
  // S (n x n) for PaperS, S_D (n x 2n) for CodeSD, empty for None.
  const Eigen::MatrixXd& S() const { return S_; }
  const Eigen::VectorXd& xi() const { return xi_; }
  // eta_{t-1} as computed by the last learning step.
  const Eigen::VectorXd& eta() const { return eta_; }
  // E = v^T v (Eq. 9) of the last summand of the last C/h update.
  double E() const { return E_; }
  double rewardFactorUsed() const { return factor_; }
  long modelSkips() const { return model_skips_; }

  // Scene initialisation and tests; dimensions are checked (a mismatch is a programming error).
  void setC(const Eigen::MatrixXd& C);
  void setH(const Eigen::VectorXd& h);
  void setA(const Eigen::MatrixXd& A);
  void setB(const Eigen::VectorXd& b);

 private:
  void computeXi(const Eigen::Ref<const Eigen::VectorXd>& x_t, const Eigen::Ref<const Eigen::VectorXd>& y_prev,
                 const Eigen::Ref<const Eigen::VectorXd>& x_prev, const Eigen::Ref<const Eigen::VectorXd>& x_prev2,
                 const Eigen::Ref<const Eigen::VectorXd>& x_prev3);
  bool updateModel(const Eigen::Ref<const Eigen::VectorXd>& y_prev);
  void computeEta();
  void updateController(double factor);
  int slot(long t) const { return static_cast<int>(((t % ring_) + ring_) % ring_); }
  void trackPhi();

  int n_, m_;
  HomeokineticParams params_;
  Rng rng_;
  int ring_;  // length of the x, y, eta history rings

  Eigen::MatrixXd C_, A_, S_;
  Eigen::VectorXd h_, b_;
  Eigen::MatrixXd x_hist_, y_hist_, eta_hist_;  // one column per step, column slot(t)

  // Preallocated work space, so that step() never touches the heap.
  Eigen::VectorXd xi_, pred_, d_, eta_, z_, shift_, Z_, tanh_Z_, g1_, zeta_, chi_, v_, v_prev_, rho_, A_v_, dh_, db_;
  Eigen::MatrixXd R_, RRt_, AtA_, dC_, dA_, dS_;  // RRt_ and AtA_ hold their L D L^T factors after use

  long t_ = 0;
  long model_skips_ = 0;
  double xi2_avg_;
  double E_ = 0.0;
  double r_ = 0.0;
  double factor_ = 1.0;
  RotationFit phi_fit_;
  PhiUnwrapper phi_unwrap_;
};

}  // namespace gso::control
