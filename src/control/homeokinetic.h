// The homeokinetic controller of the paper (Sec. 3, guided by Eq. 12 of Sec. 5), written from the
// equations of the paper and of the authors' InvertMotorNStep as the facts sheet (Sec. 2.3) describes it.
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
// are the HEAD code (the only controller code that survives, see the facts sheet Sec. 0) with the
// April-2007 sphere experiment's settings (rootE 3, S_D model).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "control/controller.h"
#include "control/reward.h"
#include "control/rotation.h"
#include "core/rng.h"

namespace gso::control {

// Which history term the world model has besides A y + b.
enum class ModelSTerm {
  None,    // x_{t+1} = A y_t + b: the barrel runs of 2006-2007 (no useS, no useSD)
  PaperS,  // Eq. 5: + S (x_t - x_{t-1}), S n x n, learned with the gradient xi (x_t - x_{t-1})^T (Eq. 6
           // writes (x_t - x_{t+1}), read as a typo). The code's useS variant, S x_t, is not offered.
  CodeSD,  // the code's useSD: + S_D d_t with d_t = [5 (x_t - x_{t-1}); 10 (x_t - 2 x_{t-1} + x_{t-2})],
           // S_D n x 2n. Used by the paper's sphere runs (reinforcement/main.cpp, 2007-04).
};

struct HomeokineticParams {
  // Each field: meaning, unit or range, and whose choice the default is ("code" = HEAD InvertMotorNStep and
  // its 2007 experiment programs, facts sheet Secs. 2-3; "paper" = the ECAL 2007 text).

  // --- rates ---
  // Controller learning rate epsilon of Eq. 11 [per control step], >= 0. Code and sphere runs: 0.1;
  // Dec-2006 barrel: 0.03. Note the update is -epsC dE/dC with E halved, see exactGradient().
  double epsC = 0.1;
  // World-model learning rate eps_M of Eq. 6 [per control step], >= 0. Code and sphere: 0.1; barrel: 0.05.
  double epsA = 0.1;

  // --- initial state (paper Sec. 4: C = A = identity, "tabula rasa") ---
  // C = cInit * I (rectangular identity if m != n); A = I, h = b = 0, S = 0. Code conf default 1;
  // Dec-2006 barrel 0.5. The code's random off-diagonal cNonDiag (default 0) is not offered.
  double cInit = 1.0;

  // --- start-up (code) ---
  // No learning while the step counter t (0 at the first step) is <= buffersize, so learning starts with
  // the (buffersize + 2)-th step, as in the code; >= 0. 50 steps = 1 s at the sphere's 50 Hz.
  int buffersize = 50;
  // The code initialises reinforcefactor to 0, so without guidance its first learning step leaves C and h
  // unchanged. With guidance the code's setReinforcement overwrites it before that step, so this acts only
  // when reward_factor == None.
  bool zero_first_factor = true;

  // --- world model (Eqs. 5-6 and the code's learnModel) ---
  // CodeSD is the paper's sphere setup (useSD); barrel scenes set None. S never enters the controller
  // gradient, as in the code.
  ModelSTerm model_s = ModelSTerm::CodeSD;
  // Extra factor on the learning rate of b (code), >= 0.
  double factorB = 0.2;
  // b also receives U(-noiseB, noiseB) per entry at every model update (code), >= 0.
  double noiseB = 0.001;
  // Entrywise clip of each A, S and b update (code constant), > 0. Disabled by squash_updates = false.
  double model_clip = 0.01;
  // Skip the model update when xi^2 > outlier_factor * <xi^2> (code), > 0.
  double outlier_factor = 5.0;
  // <xi^2> <- (1 - rate) <xi^2> + rate xi^2, updated before the outlier test (code), in (0, 1].
  double xi2_avg_rate = 0.001;
  // Initial <xi^2> (code's xsi_norm_avg), >= 0.
  double xi2_avg_init = 0.2;

  // --- controller update (code's calcCandHUpdates; each option off = the plain gradient of Eq. 11) ---
  // Number of past steps s = 1..steps summed in the C/h update (code), 1..1000. Dec-2006 barrel: 2.
  int steps = 1;
  // Use tanh(eta) rather than eta as the shift sigma (code).
  bool tanh_eta = true;
  // Clip eta to +-eta_clip where it is computed (code, "new 18.10.2007": after the paper). Default on, like
  // clip_v: HEAD is the only controller code that survives, so on reproduces a known program; set both
  // false for the best guess at the April-2007 code.
  bool clip_eta = true;
  double eta_clip = 0.5;  // > 0
  // Clip sigma = tanh(eta_{t-s}) + v_{s-1} to +-1 (code). Matters only for steps > 1 or large eta.
  bool clip_sigma = true;
  // Evaluate g' and g'' at Z = clip3(z) + clip1(sigma) instead of at z (code's "Mittelwertsatz").
  bool mittelwertsatz = true;
  // chi = (R R^T + regularisation I)^{-1} zeta (code), >= 0.
  double regularisation = 0.001;
  // Clip v to +-v_clip (code, "New Georg 10.2007": after the paper); see clip_eta for the default.
  bool clip_v = true;
  double v_clip = 1.0;  // > 0
  // Bit 1: the C/h update times 0.1 / sqrt(v^T v + 1e-6), i.e. descent on 0.1 sqrt(E); bit 2: the model
  // update times 0.1 / sqrt(xi^2 + 1e-6). 0..3. Code default 0, but every 2007 experiment sets 3.
  int rootE = 3;
  // The same bits with 0.01 / (E + 1e-6) (descent on log E); rootE wins where both are set. 0..3. Code: 0.
  int logaE = 0;
  // Clip C updates to +-squashsize, h updates to +-10 squashsize, A/S/b updates to +-model_clip (code).
  bool squash_updates = true;
  double squashsize = 0.01;  // > 0 (code)
  // eta = (A^T A + pinv_regularisation I)^{-1} A^T xi, >= 0. Code: 0. Must be > 0 (as must regularisation)
  // when n < m, where A^T A and R R^T are singular.
  double pinv_regularisation = 0.0;

  // --- guidance (Eq. 12) ---
  // How the reward r passed to step() scales that step's C/h update. Unguided by default; guided scenes
  // choose Paper (Eq. 12), Code099 (HEAD) or Code095Linear (the HEAD header comment, maybe 2007).
  RewardFactor reward_factor = RewardFactor::None;

  // All clips, squashings, regularisers and normalisers off (rootE = logaE = 0, no reward, no zero first
  // factor): the C/h update is then exactly -epsC dE'/dC, -epsC dE'/dh with E' = E / 2 as derived in
  // homeokinetic.cpp (checked against finite differences by a test).
  static HomeokineticParams exactGradient();
};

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
  std::vector<std::string> internalNames() const override;
  void internals(double* out) const override;
  int numInternals() const;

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
  long stepCount() const { return t_; }
  long modelSkips() const { return model_skips_; }

  // Scene initialisation and tests; dimensions are checked (a mismatch is a programming error).
  void setC(const Eigen::MatrixXd& C);
  void setH(const Eigen::VectorXd& h);
  void setA(const Eigen::MatrixXd& A);
  void setB(const Eigen::VectorXd& b);
  void setS(const Eigen::MatrixXd& S);

 private:
  void computeXi(const Eigen::Ref<const Eigen::VectorXd>& x_t,
                 const Eigen::Ref<const Eigen::VectorXd>& y_prev,
                 const Eigen::Ref<const Eigen::VectorXd>& x_prev,
                 const Eigen::Ref<const Eigen::VectorXd>& x_prev2,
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
  Eigen::VectorXd xi_, pred_, d_, eta_, z_, shift_, Z_, tanh_Z_, g1_, zeta_, chi_, v_, v_prev_, rho_, A_v_,
      dh_, db_;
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
