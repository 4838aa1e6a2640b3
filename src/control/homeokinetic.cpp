#include "control/homeokinetic.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include "control/limits.h"
#include "core/error.h"
#include "core/state_io.h"

namespace gso::control {

namespace {

// The code's fixed constants of the C/h update (docs/model.md §5): the Mittelwertsatz evaluates g' at
// clip3(z) + clip1(sigma), and the error normalisers are 0.1 / sqrt(E + 1e-6) and 0.01 / (E + 1e-6).
constexpr double kZClip = 3.0;
constexpr double kShiftClip = 1.0;
constexpr double kRootScale = 0.1;
constexpr double kLogScale = 0.01;
constexpr double kErrorFloor = 1e-6;
// The code clips h updates ten times wider than C updates.
constexpr double kHClipFactor = 10.0;

template <typename Derived>
void clipInPlace(Eigen::MatrixBase<Derived>& a, double limit) {
  a = a.cwiseMax(-limit).cwiseMin(limit);
}

const HomeokineticParams& validated(const HomeokineticParams& p) {
  validate(p);
  return p;
}

using ConstVec = Eigen::Ref<const Eigen::VectorXd>;

// A small symmetric positive definite M is factorised in place as L D L^T without pivoting (L in the strictly
// lower part, D on the diagonal) and then solved against. Written out because Eigen's dynamic-size LDLT and
// GEMV dispatch cost more than the arithmetic at n, m <= 4. A pivot that is not positive (M singular to
// rounding) makes that component 0, as Eigen's LDLT does with its pseudo-inverse of D, so a degenerate M
// cannot produce inf or NaN.
void ldltFactorInPlace(Eigen::MatrixXd& M) {
  const int k = static_cast<int>(M.rows());
  for (int j = 0; j < k; ++j) {
    double d = M(j, j);
    for (int p = 0; p < j; ++p) d -= M(j, p) * M(j, p) * M(p, p);
    M(j, j) = d;
    const double inv_d = d > 0.0 ? 1.0 / d : 0.0;
    for (int i = j + 1; i < k; ++i) {
      double l = M(i, j);
      for (int p = 0; p < j; ++p) l -= M(i, p) * M(j, p) * M(p, p);
      M(i, j) = l * inv_d;
    }
  }
}

// b <- (L D L^T)^{-1} b with the factor from ldltFactorInPlace.
void ldltSolveInPlace(const Eigen::MatrixXd& LD, Eigen::VectorXd& b) {
  const int k = static_cast<int>(LD.rows());
  for (int i = 0; i < k; ++i) {
    for (int p = 0; p < i; ++p) b(i) -= LD(i, p) * b(p);
  }
  for (int i = 0; i < k; ++i) b(i) = LD(i, i) > 0.0 ? b(i) / LD(i, i) : 0.0;
  for (int i = k - 1; i >= 0; --i) {
    for (int p = i + 1; p < k; ++p) b(i) -= LD(p, i) * b(p);
  }
}

}  // namespace

HomeokineticParams HomeokineticParams::exactGradient() {
  HomeokineticParams p;
  p.zero_first_factor = false;
  p.tanh_eta = false;
  p.clip_eta = false;
  p.clip_sigma = false;
  p.mittelwertsatz = false;
  p.regularisation = 0.0;
  p.clip_v = false;
  p.rootE = 0;
  p.logaE = 0;
  p.squash_updates = false;
  p.reward_factor = RewardFactor::None;
  return p;
}

void validate(const HomeokineticParams& p) {
  for (const auto& b : kHomeokineticBounds) requireWithin(b.value(p), b.limit);
}

Homeokinetic::Homeokinetic(int num_sensors, int num_motors, const HomeokineticParams& params, Rng rng)
    : n_(num_sensors),
      m_(num_motors),
      params_(validated(params)),
      rng_(rng),
      // x_{t-3} for the S_D term and x_{t-steps}, eta_{t-steps} for the C/h update.
      ring_(std::max(params.steps + 1, 4)),
      xi2_avg_(params.xi2_avg_init) {
  if (n_ < 1 || m_ < 1) {
    throw UserError("homeokinetic controller needs >= 1 sensor and >= 1 motor, got n = " + std::to_string(n_) +
                    ", m = " + std::to_string(m_));
  }
  if (n_ < m_ && (params_.pinv_regularisation <= 0.0 || params_.regularisation <= 0.0)) {
    throw UserError("homeokinetic controller with fewer sensors (n = " + std::to_string(n_) +
                    ") than motors (m = " + std::to_string(m_) +
                    ") needs pinv_regularisation > 0 and regularisation > 0: A^T A and R R^T are singular");
  }
  C_ = params_.cInit * Eigen::MatrixXd::Identity(m_, n_);
  h_ = Eigen::VectorXd::Zero(m_);
  A_ = Eigen::MatrixXd::Identity(n_, m_);
  b_ = Eigen::VectorXd::Zero(n_);
  const int s_cols = params_.model_s == ModelSTerm::None ? 0 : (params_.model_s == ModelSTerm::PaperS ? n_ : 2 * n_);
  S_ = Eigen::MatrixXd::Zero(n_, s_cols);
  d_ = Eigen::VectorXd::Zero(s_cols);
  dS_ = Eigen::MatrixXd::Zero(n_, s_cols);

  x_hist_ = Eigen::MatrixXd::Zero(n_, ring_);
  y_hist_ = Eigen::MatrixXd::Zero(m_, ring_);
  eta_hist_ = Eigen::MatrixXd::Zero(m_, ring_);

  for (Eigen::VectorXd* vn : {&xi_, &pred_, &A_v_, &db_}) *vn = Eigen::VectorXd::Zero(n_);
  for (Eigen::VectorXd* vm : {&eta_, &z_, &shift_, &Z_, &tanh_Z_, &g1_, &zeta_, &chi_, &v_, &v_prev_, &rho_, &dh_}) {
    *vm = Eigen::VectorXd::Zero(m_);
  }
  R_ = Eigen::MatrixXd::Zero(m_, m_);
  RRt_ = Eigen::MatrixXd::Zero(m_, m_);
  AtA_ = Eigen::MatrixXd::Zero(m_, m_);
  dC_ = Eigen::MatrixXd::Zero(m_, n_);
  dA_ = Eigen::MatrixXd::Zero(n_, m_);
  trackPhi();
}

void Homeokinetic::step(double, const double* x, double r, double* y) {
  const int k = slot(t_);
  x_hist_.col(k) = Eigen::Map<const Eigen::VectorXd>(x, n_);
  // Eqs. 1-3 with the C and h of before this step's learning, as in the code.
  // lazyProduct: plain coefficient loops, cheaper than Eigen's GEMV dispatch at these sizes.
  z_.noalias() = C_.lazyProduct(x_hist_.col(k));
  z_ += h_;
  y_hist_.col(k) = z_.array().tanh().matrix();
  Eigen::Map<Eigen::VectorXd>(y, m_) = y_hist_.col(k);

  r_ = r;
  factor_ = rewardFactor(params_.reward_factor, r);
  if (t_ > params_.buffersize) {
    if (t_ == params_.buffersize + 1 && params_.zero_first_factor && params_.reward_factor == RewardFactor::None) {
      factor_ = 0.0;
    }
    const int k1 = slot(t_ - 1);
    computeXi(x_hist_.col(k), y_hist_.col(k1), x_hist_.col(k1), x_hist_.col(slot(t_ - 2)), x_hist_.col(slot(t_ - 3)));
    computeEta();
    updateController(factor_);
    updateModel(y_hist_.col(k1));
  }
  trackPhi();
  ++t_;
}

// Eq. 5 evaluated one step back: xi_t = x_t - (A y_{t-1} + b + S term(x_{t-1}, x_{t-2}, x_{t-3})).
void Homeokinetic::computeXi(const ConstVec& x_t, const ConstVec& y_prev, const ConstVec& x_prev,
                             const ConstVec& x_prev2, const ConstVec& x_prev3) {
  pred_.noalias() = A_.lazyProduct(y_prev);
  pred_ += b_;
  switch (params_.model_s) {
    case ModelSTerm::None:
      break;
    case ModelSTerm::PaperS:
      d_ = x_prev - x_prev2;
      pred_.noalias() += S_.lazyProduct(d_);
      break;
    case ModelSTerm::CodeSD:
      // The code's scaled first and second differences (calcDerivatives).
      d_.head(n_) = 5.0 * (x_prev - x_prev2);
      d_.tail(n_) = 10.0 * (x_prev - 2.0 * x_prev2 + x_prev3);
      pred_.noalias() += S_.lazyProduct(d_);
      break;
  }
  xi_ = x_t - pred_;
}

// Eq. 6 (delta rule on E_F = xi^T xi), with the code's outlier skip, normaliser, clip and bias noise.
bool Homeokinetic::updateModel(const ConstVec& y_prev) {
  const double xi2 = xi_.squaredNorm();
  xi2_avg_ = (1.0 - params_.xi2_avg_rate) * xi2_avg_ + params_.xi2_avg_rate * xi2;
  if (xi2 > params_.outlier_factor * xi2_avg_) {
    // A sudden jump (collision, numerical kick) would wreck the model, which needs many steps to relearn.
    ++model_skips_;
    return false;
  }
  double f = 1.0;
  if (params_.logaE & 2) f = kLogScale / (xi2 + kErrorFloor);
  if (params_.rootE & 2) f = kRootScale / std::sqrt(xi2 + kErrorFloor);
  const double rate = params_.epsA * f;
  const bool squash = params_.squash_updates;
  const double clip = params_.model_clip;

  dA_.noalias() = rate * xi_ * y_prev.transpose();
  if (squash) clipInPlace(dA_, clip);
  A_ += dA_;
  if (S_.cols() > 0) {
    dS_.noalias() = rate * xi_ * d_.transpose();
    if (squash) clipInPlace(dS_, clip);
    S_ += dS_;
  }
  db_ = (rate * params_.factorB) * xi_;
  // The noise keeps b exploring when xi is tiny; drawn in a fixed order so runs are reproducible.
  for (int i = 0; i < n_; ++i) db_(i) += rng_.uniform(-params_.noiseB, params_.noiseB);
  if (squash) clipInPlace(db_, clip);
  b_ += db_;
  return true;
}

bool Homeokinetic::learnModel(const double* x_t, const double* y_prev, const double* x_prev, const double* x_prev2,
                              const double* x_prev3) {
  using Map = Eigen::Map<const Eigen::VectorXd>;
  computeXi(Map(x_t, n_), Map(y_prev, m_), Map(x_prev, n_), Map(x_prev2, n_), Map(x_prev3, n_));
  return updateModel(Map(y_prev, m_));
}

// The model error seen in motor space: eta_{t-1} = (A^T A)^{-1} A^T xi_t, the least-squares motor change that
// would have explained xi_t.
void Homeokinetic::computeEta() {
  AtA_.noalias() = A_.transpose().lazyProduct(A_);
  AtA_.diagonal().array() += params_.pinv_regularisation;
  eta_.noalias() = A_.transpose().lazyProduct(xi_);
  ldltFactorInPlace(AtA_);
  ldltSolveInPlace(AtA_, eta_);
  if (params_.clip_eta) clipInPlace(eta_, params_.eta_clip);
  eta_hist_.col(slot(t_ - 1)) = eta_;
}

// Eqs. 9-11: gradient descent on the time-loop error.
//
// The quantity descended. Per summand s (for steps = 1 there is one, s = 1) let x = x_{t-s}, z = C x + h,
// sigma the shift (eta_{t-s}, or tanh(eta_{t-s}) + v_{s-1} with the code's options), G' = diag(g'(z)),
// R = C A (m x m) and
//   zeta = G'^{-1} sigma,  chi = (R R^T)^{-1} zeta,  v = R^T chi,
//   E = v^T v = zeta^T (R R^T)^{-1} zeta          (v = R^{-1} G'^{-1} sigma when R is invertible).
// This is Eq. 10 in motor space: G' R is the Jacobian of y_t -> y_{t+1} through the model, so v is the input
// shift that explains the model error sigma. E depends on C and h through z (in zeta) and through R;
// sigma, x and A are held fixed (they are data and the model, not controller parameters). With g = tanh,
// g'' = -2 tanh(z) g', so d zeta = 2 tanh(z) .* zeta .* dz, and d(R R^T) = dC A R^T + R A^T dC^T:
//   dE = 2 chi^T d zeta - chi^T d(R R^T) chi = 2 rho^T (dC x + dh) - 2 chi^T dC A v,
//   rho = 2 tanh(z) .* chi .* zeta,
// hence dE/dC = 2 (rho x^T - chi (A v)^T) and dE/dh = 2 rho. The code's update (docs/model.md §5)
//   dC = epsC (chi (A v)^T - rho x^T),  dh = -epsC rho
// is therefore exactly -epsC dE'/dC, -epsC dE'/dh with E' = E / 2 (Eq. 11's epsilon is epsC / 2), when
// every option of HomeokineticParams::exactGradient() is off. The g'' term rho is what pushes z out of
// saturation and drives h. rootE bit 1 multiplies by 0.1 / sqrt(E + 1e-6), turning this into
// -epsC d(0.1 sqrt(E + 1e-6)); logaE bit 1 gives -epsC d(0.005 log(E + 1e-6)). The code's extras (tanh of
// eta, Z = clip3(z) + clip1(sigma) in g' and g'', the 0.001 regulariser, the v clip, the update clips) make
// the update an approximation of this gradient. The model's S terms do not enter E (as in the code).
void Homeokinetic::updateController(double factor) {
  const HomeokineticParams& p = params_;
  dC_.setZero();
  dh_.setZero();
  v_prev_.setZero();
  R_.noalias() = C_.lazyProduct(A_);
  RRt_.noalias() = R_.lazyProduct(R_.transpose());
  RRt_.diagonal().array() += p.regularisation;
  ldltFactorInPlace(RRt_);  // once: every summand solves against the same R R^T
  for (int s = 1; s <= p.steps; ++s) {
    const int ks = slot(t_ - s);
    const auto x = x_hist_.col(ks);
    if (p.tanh_eta) {
      shift_ = eta_hist_.col(ks).array().tanh().matrix();
    } else {
      shift_ = eta_hist_.col(ks);
    }
    shift_ += v_prev_;
    if (p.clip_sigma) clipInPlace(shift_, kShiftClip);
    z_.noalias() = C_.lazyProduct(x);
    z_ += h_;
    if (p.mittelwertsatz) {
      // Mean value theorem: g(z + sigma) - g(z) = g'(Z) sigma for some Z between, approximated by z + sigma.
      Z_ = z_.cwiseMax(-kZClip).cwiseMin(kZClip) + shift_.cwiseMax(-kShiftClip).cwiseMin(kShiftClip);
    } else {
      Z_ = z_;
    }
    tanh_Z_ = Z_.array().tanh().matrix();
    g1_ = (1.0 - tanh_Z_.array().square()).matrix();
    zeta_ = shift_.cwiseQuotient(g1_);
    chi_ = zeta_;
    ldltSolveInPlace(RRt_, chi_);
    v_.noalias() = R_.transpose().lazyProduct(chi_);
    if (p.clip_v) clipInPlace(v_, p.v_clip);
    rho_ = (2.0 * tanh_Z_.array() * chi_.array() * zeta_.array()).matrix();
    A_v_.noalias() = A_.lazyProduct(v_);
    dC_.noalias() += chi_ * A_v_.transpose();
    dC_.noalias() -= rho_ * x.transpose();
    dh_ -= rho_;
    v_prev_ = v_;
  }
  E_ = v_.squaredNorm();
  double f = 1.0;
  if (p.logaE & 1) f = kLogScale / (E_ + kErrorFloor);
  if (p.rootE & 1) f = kRootScale / std::sqrt(E_ + kErrorFloor);
  const double scale = p.epsC * f * factor;
  dC_ *= scale;
  dh_ *= scale;
  if (p.squash_updates) {
    clipInPlace(dC_, p.squashsize);
    clipInPlace(dh_, kHClipFactor * p.squashsize);
  }
  C_ += dC_;
  h_ += dh_;
}

void Homeokinetic::trackPhi() {
  if (n_ == 2 && m_ == 2) {
    // The 2x2 angle can wrap, so it is followed at every step; the 3x3 angle lies in [0, pi] and is fitted on
    // demand in internals().
    phi_fit_ = fitRotation2(Eigen::Matrix2d(C_));
    phi_unwrap_.update(phi_fit_.phi);
  }
}

int Homeokinetic::numInternals() const {
  const int phi_cols = (n_ == m_ && (n_ == 2 || n_ == 3)) ? 4 : 0;
  return static_cast<int>(C_.size() + h_.size() + A_.size() + b_.size() + S_.size()) + 4 + phi_cols;
}

std::vector<ColumnGroup> Homeokinetic::internalColumns() const {
  using G = ColumnGroup;
  std::vector<G> groups{
      G::matrix("C", static_cast<int>(C_.rows()), static_cast<int>(C_.cols()), "", "controller matrix C (Eq. 1)"),
      G::vector("h", static_cast<int>(h_.size()), "_", "", "controller bias h (Eq. 1)"),
      G::matrix("A", static_cast<int>(A_.rows()), static_cast<int>(A_.cols()), "", "world model A (Eq. 5)"),
      G::vector("b", static_cast<int>(b_.size()), "_", "", "world model bias b (Eq. 5)")};
  if (S_.size() > 0) {
    const bool sd = params_.model_s == ModelSTerm::CodeSD;
    groups.push_back(
        G::matrix(sd ? "SD" : "S", static_cast<int>(S_.rows()), static_cast<int>(S_.cols()), "",
                  sd ? "the code's history term S_D on the 1st and 2nd differences of x" : "history term S (Eq. 5)"));
  }
  groups.push_back(G::scalar("xi_norm", "", "|xi|, the world model's error on this step (Eq. 5)"));
  groups.push_back(G::scalar("E", "", "time-loop error E = v^T v of the last C/h update (Eq. 9)"));
  groups.push_back(G::scalar("r", "", "the reward this step's learning saw"));
  groups.push_back(G::scalar("reward_factor", "", "the factor of Eq. 12 that scaled this step's C/h update"));
  if (n_ == m_ && (n_ == 2 || n_ == 3)) {
    groups.push_back(
        G::scalar("phi", "rad", "rotation angle phi of C (2 x 2: unwrapped over steps; 3 x 3: in [0, pi])"));
    groups.push_back(G::scalar("phi_u", "", "scale u of the rotation fitted to C = u R + residual"));
    groups.push_back(G::scalar("phi_residual", "", "size of the part of C that is not a scaled rotation, over |u R|"));
    groups.push_back(G::scalar("phi_det", "", "sign of det C (+1 rotation, -1 reflection)"));
  }
  return groups;
}

namespace {

constexpr const char* kStateFormat = "gso-homeokinetic-state-1";

void writeMatrix(StateWriter& w, const char* name, const Eigen::MatrixXd& M) {
  w.tag(name);
  w.i64(M.rows());
  w.i64(M.cols());
  w.f64s(std::vector<double>(M.data(), M.data() + M.size()));
}

// Into M, which has the shape this controller's parameters give it: a state of another shape is refused.
void readMatrix(StateReader& r, const char* name, Eigen::MatrixXd& M) {
  r.tag(name);
  const long long rows = r.i64(), cols = r.i64();
  const std::vector<double> v = r.f64s();
  if (rows != M.rows() || cols != M.cols() || static_cast<long long>(v.size()) != rows * cols) {
    r.fail(std::string(name) + " is " + std::to_string(rows) + " x " + std::to_string(cols) + ", this controller's " +
           std::to_string(M.rows()) + " x " + std::to_string(M.cols()));
  }
  std::copy(v.begin(), v.end(), M.data());
}

}  // namespace

std::string Homeokinetic::state() const {
  StateWriter w;
  w.tag(kStateFormat);
  for (const auto& [name, M] : std::initializer_list<std::pair<const char*, const Eigen::MatrixXd*>>{
           {"C", &C_}, {"A", &A_}, {"S", &S_}, {"x_hist", &x_hist_}, {"y_hist", &y_hist_}, {"eta_hist", &eta_hist_}}) {
    writeMatrix(w, name, *M);
  }
  for (const auto& [name, v] : std::initializer_list<std::pair<const char*, const Eigen::VectorXd*>>{
           {"h", &h_}, {"b", &b_}, {"xi", &xi_}, {"eta", &eta_}}) {
    writeMatrix(w, name, *v);
  }
  w.tag("counts");
  w.i64(t_);
  w.i64(model_skips_);
  w.tag("scalars");
  for (const double x : {xi2_avg_, E_, r_, factor_, phi_fit_.phi, phi_fit_.u, phi_fit_.residual}) w.f64(x);
  w.i64(phi_fit_.det_sign);
  w.tag("phi");
  w.boolean(phi_unwrap_.started());
  w.f64(phi_unwrap_.value());
  rng_.save(w);
  return w.data();
}

void Homeokinetic::restore(std::string_view bytes, const std::string& what) {
  StateReader r(bytes, what);
  r.tag(kStateFormat);
  // Read into a copy, so a refused state leaves this controller as it was.
  Homeokinetic next = *this;
  for (const auto& [name, M] :
       std::initializer_list<std::pair<const char*, Eigen::MatrixXd*>>{{"C", &next.C_},
                                                                       {"A", &next.A_},
                                                                       {"S", &next.S_},
                                                                       {"x_hist", &next.x_hist_},
                                                                       {"y_hist", &next.y_hist_},
                                                                       {"eta_hist", &next.eta_hist_}}) {
    readMatrix(r, name, *M);
  }
  for (const auto& [name, v] : std::initializer_list<std::pair<const char*, Eigen::VectorXd*>>{
           {"h", &next.h_}, {"b", &next.b_}, {"xi", &next.xi_}, {"eta", &next.eta_}}) {
    Eigen::MatrixXd column = *v;
    readMatrix(r, name, column);
    *v = column;
  }
  r.tag("counts");
  next.t_ = static_cast<long>(r.i64());
  next.model_skips_ = static_cast<long>(r.i64());
  r.tag("scalars");
  for (double* x : {&next.xi2_avg_, &next.E_, &next.r_, &next.factor_, &next.phi_fit_.phi, &next.phi_fit_.u,
                    &next.phi_fit_.residual})
    *x = r.f64();
  next.phi_fit_.det_sign = static_cast<int>(r.i64());
  r.tag("phi");
  const bool started = r.boolean();
  next.phi_unwrap_.restore(started, r.f64());
  next.rng_.load(r);
  r.end();
  if (next.t_ < 0) r.fail("a negative step count");
  *this = std::move(next);
}

void Homeokinetic::internals(double* out) const {
  // Row-major, matching internalColumns().
  auto matrix = [&out](const Eigen::MatrixXd& M) {
    for (int i = 0; i < M.rows(); ++i) {
      for (int j = 0; j < M.cols(); ++j) *out++ = M(i, j);
    }
  };
  matrix(C_);
  for (int i = 0; i < h_.size(); ++i) *out++ = h_(i);
  matrix(A_);
  for (int i = 0; i < b_.size(); ++i) *out++ = b_(i);
  matrix(S_);
  *out++ = xi_.norm();
  *out++ = E_;
  *out++ = r_;
  *out++ = factor_;
  if (n_ == m_ && (n_ == 2 || n_ == 3)) {
    RotationFit f = phi_fit_;
    double phi = phi_unwrap_.value();
    if (n_ == 3) {
      f = fitRotation3(Eigen::Matrix3d(C_));
      phi = f.phi;
    }
    *out++ = phi;
    *out++ = f.u;
    *out++ = f.residual;
    *out++ = f.det_sign;
  }
}

void Homeokinetic::setC(const Eigen::MatrixXd& C) {
  GSO_CHECK(C.rows() == m_ && C.cols() == n_, "C must be m x n");
  C_ = C;
  phi_unwrap_.reset();
  trackPhi();
}

void Homeokinetic::setH(const Eigen::VectorXd& h) {
  GSO_CHECK(h.size() == m_, "h must have m entries");
  h_ = h;
}

void Homeokinetic::setA(const Eigen::MatrixXd& A) {
  GSO_CHECK(A.rows() == n_ && A.cols() == m_, "A must be n x m");
  A_ = A;
}

void Homeokinetic::setB(const Eigen::VectorXd& b) {
  GSO_CHECK(b.size() == n_, "b must have n entries");
  b_ = b;
}

}  // namespace gso::control
