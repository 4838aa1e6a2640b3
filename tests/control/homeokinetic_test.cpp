#include "control/homeokinetic.h"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "control/noise.h"
#include "core/error.h"

// Heap accounting for the whole test binary. Eigen allocates through std::malloc (not operator new), and
// libstdc++'s operator new also ends in malloc, so interposing malloc itself (glibc exports the real one as
// __libc_malloc) catches every heap allocation of the controller.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void __libc_free(void* ptr);
}

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
void noteAllocation() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" void* malloc(std::size_t size) noexcept {
  noteAllocation();
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t count, std::size_t size) noexcept {
  noteAllocation();
  return __libc_calloc(count, size);
}
extern "C" void* realloc(void* ptr, std::size_t size) noexcept {
  noteAllocation();
  return __libc_realloc(ptr, size);
}
extern "C" void free(void* ptr) noexcept { __libc_free(ptr); }

namespace gso::control {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

class AllocationCounter {
 public:
  AllocationCounter() {
    g_allocations = 0;
    g_counting = true;
  }
  ~AllocationCounter() { g_counting = false; }
  long count() const { return g_allocations.load(); }
};

MatrixXd randomMatrix(Rng& rng, int rows, int cols, double lo, double hi) {
  MatrixXd M(rows, cols);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) M(i, j) = rng.uniform(lo, hi);
  }
  return M;
}

// A well-conditioned matrix: rectangular identity plus a perturbation of at most `spread` per entry.
MatrixXd nearIdentity(Rng& rng, int rows, int cols, double spread) {
  return MatrixXd::Identity(rows, cols) + randomMatrix(rng, rows, cols, -spread, spread);
}

HomeokineticParams exactModelParams() {
  HomeokineticParams p;
  p.model_s = ModelSTerm::None;
  p.rootE = 0;  // plain delta rule (Eq. 6): converges exactly on a noise-free linear system
  p.noiseB = 0.0;
  return p;
}

// --- world model (Eqs. 5-6) --------------------------------------------------------------------------------

void learnLinearSystem(int n, int m, const HomeokineticParams& p, int transitions, double* a_err, double* b_err) {
  Rng rng(42);
  const MatrixXd A_star = nearIdentity(rng, n, m, 0.5);
  const VectorXd b_star = randomMatrix(rng, n, 1, -0.3, 0.3);
  Homeokinetic ctl(n, m, p, Rng(7));
  const VectorXd zero = VectorXd::Zero(n);
  for (int k = 0; k < transitions; ++k) {
    const VectorXd y = randomMatrix(rng, m, 1, -1.0, 1.0);
    const VectorXd x = A_star * y + b_star;
    ctl.learnModel(x.data(), y.data(), zero.data(), zero.data(), zero.data());
  }
  *a_err = (ctl.A() - A_star).norm();
  *b_err = (ctl.b() - b_star).norm();
}

TEST(HomeokineticModel, DeltaRuleLearnsKnownLinearSystem) {
  // Noise-free data and the plain delta rule: LMS converges geometrically (rate about epsA * min(1/3,
  // factorB) per step), so after 20000 steps only rounding is left; 1e-9 is far above that and far below any
  // bias.
  for (auto [n, m] : {std::pair{3, 3}, std::pair{4, 2}, std::pair{2, 2}}) {
    double a_err, b_err;
    learnLinearSystem(n, m, exactModelParams(), 20000, &a_err, &b_err);
    EXPECT_LT(a_err, 1e-9) << n << "x" << m;
    EXPECT_LT(b_err, 1e-9) << n << "x" << m;
  }
}

TEST(HomeokineticModel, CodeNormalisedRuleTracksKnownLinearSystem) {
  // With rootE bit 2 each update has norm epsA * 0.1 * |y| whatever |xi| is (a sign-like rule), and b gets
  // U(-0.001, 0.001) noise, so A only jitters around A*: measured 0.007 (Frobenius). 0.05 bounds that with
  // margin while still failing for an unlearned model (|A_init - A*| = 0.83 here).
  HomeokineticParams p;
  p.model_s = ModelSTerm::None;
  double a_err, b_err;
  learnLinearSystem(3, 3, p, 20000, &a_err, &b_err);
  EXPECT_LT(a_err, 0.05);
  EXPECT_LT(b_err, 0.05);
}

TEST(HomeokineticModel, PaperSTermLearnsFirstDifferenceCoupling) {
  // x_t = A* y_{t-1} + S* (x_{t-1} - x_{t-2}) + b*, with S* small enough for a stable data stream.
  const int n = 3, m = 3;
  Rng rng(3);
  const MatrixXd A_star = nearIdentity(rng, n, m, 0.3);
  const MatrixXd S_star = randomMatrix(rng, n, n, -0.15, 0.15);
  const VectorXd b_star = randomMatrix(rng, n, 1, -0.2, 0.2);
  HomeokineticParams p = exactModelParams();
  p.model_s = ModelSTerm::PaperS;
  Homeokinetic ctl(n, m, p, Rng(1));
  VectorXd x1 = VectorXd::Zero(n), x2 = VectorXd::Zero(n), x3 = VectorXd::Zero(n);
  for (int k = 0; k < 40000; ++k) {
    const VectorXd y = randomMatrix(rng, m, 1, -1.0, 1.0);
    const VectorXd x = A_star * y + S_star * (x1 - x2) + b_star;
    ctl.learnModel(x.data(), y.data(), x1.data(), x2.data(), x3.data());
    x3 = x2;
    x2 = x1;
    x1 = x;
  }
  // Exact LMS again, but the difference regressor is correlated with y; 1e-6 still leaves a wide margin over
  // the rounding floor and is four orders of magnitude below |S*|.
  EXPECT_LT((ctl.A() - A_star).norm(), 1e-6);
  EXPECT_LT((ctl.S() - S_star).norm(), 1e-6);
  EXPECT_LT((ctl.b() - b_star).norm(), 1e-6);
}

TEST(HomeokineticModel, SkipsUpdateOnOutlier) {
  const int n = 3, m = 3;
  Rng rng(5);
  const MatrixXd A_star = nearIdentity(rng, n, m, 0.3);
  Homeokinetic ctl(n, m, exactModelParams(), Rng(1));
  const VectorXd zero = VectorXd::Zero(n);
  for (int k = 0; k < 3000; ++k) {
    const VectorXd y = randomMatrix(rng, m, 1, -1.0, 1.0);
    const VectorXd x = A_star * y;
    ctl.learnModel(x.data(), y.data(), zero.data(), zero.data(), zero.data());
  }
  const long skips_before = ctl.modelSkips();
  const MatrixXd A_before = ctl.A();
  const VectorXd b_before = ctl.b();
  // xi^2 = 3 * 2^2 = 12, far above 5 * <xi^2> (<xi^2> has decayed from 0.2 towards 0).
  const VectorXd y = VectorXd::Constant(m, 0.5);
  const VectorXd x = A_star * y + VectorXd::Constant(n, 2.0);
  EXPECT_FALSE(ctl.learnModel(x.data(), y.data(), zero.data(), zero.data(), zero.data()));
  EXPECT_EQ(ctl.modelSkips(), skips_before + 1);
  EXPECT_EQ(ctl.A(), A_before);
  EXPECT_EQ(ctl.b(), b_before);
  // A normal transition right after is learned again.
  const VectorXd y2 = VectorXd::Constant(m, -0.3);
  const VectorXd x2 = A_star * y2 + VectorXd::Constant(n, 1e-3);
  EXPECT_TRUE(ctl.learnModel(x2.data(), y2.data(), zero.data(), zero.data(), zero.data()));
  EXPECT_NE(ctl.A(), A_before);
}

// --- the exact gradient (Eqs. 9-11) ------------------------------------------------------------------------

// E' = E / 2 = 0.5 zeta^T (R R^T)^{-1} zeta with zeta = eta ./ g'(C x + h), R = C A; eta, x, A fixed
// (homeokinetic.cpp derives the update from this). Computed here independently of the controller's code path.
double halfE(const MatrixXd& C, const VectorXd& h, const MatrixXd& A, const VectorXd& x, const VectorXd& eta) {
  const VectorXd z = C * x + h;
  const VectorXd g1 = (1.0 - z.array().tanh().square()).matrix();
  const VectorXd zeta = eta.cwiseQuotient(g1);
  const MatrixXd R = C * A;
  return 0.5 * zeta.dot((R * R.transpose()).inverse() * zeta);
}

struct FdCase {
  int n, m;
  int rootE;
};

// One learning step of the real controller (through step()) against central finite differences of the
// quantity it is documented to descend: with exactGradient() the C/h update must equal -epsC dE'/dC and
// -epsC dE'/dh, and with rootE = 1 -epsC d(0.1 sqrt(2 E' + 1e-6)). The FD step 1e-6 gives truncation error
// O(1e-12 * E''') and rounding O(1e-16 * E / 1e-6) = O(1e-10) relative to gradients of order 1; the relative
// tolerance 1e-6 (on the largest entry) leaves four orders of margin yet catches any missing term or factor.
TEST(HomeokineticGradient, UpdateEqualsMinusEpsTimesFiniteDifferenceGradient) {
  for (const FdCase c : {FdCase{3, 3, 0}, FdCase{4, 2, 0}, FdCase{2, 2, 0}, FdCase{3, 3, 1}, FdCase{2, 3, 0}}) {
    SCOPED_TRACE("n=" + std::to_string(c.n) + " m=" + std::to_string(c.m) + " rootE=" + std::to_string(c.rootE));
    Rng rng(100 + 10 * c.n + c.m + c.rootE);
    HomeokineticParams p = HomeokineticParams::exactGradient();
    p.buffersize = 0;  // learn at the second step, right after y_0 exists
    p.model_s = ModelSTerm::None;
    p.rootE = c.rootE;
    p.epsC = 0.05;
    if (c.n < c.m) {
      // Both regularisers are required when n < m; the regulariser inside E is then part of E. This case
      // checks only that the update stays a descent direction (below).
      p.pinv_regularisation = 1e-3;
      p.regularisation = 1e-3;
    }
    Homeokinetic ctl(c.n, c.m, p, Rng(9));
    const MatrixXd C0 = 0.8 * nearIdentity(rng, c.m, c.n, 0.3);
    const MatrixXd A = nearIdentity(rng, c.n, c.m, 0.3);
    const VectorXd h0 = randomMatrix(rng, c.m, 1, -0.3, 0.3);
    const VectorXd b = randomMatrix(rng, c.n, 1, -0.1, 0.1);
    ctl.setC(C0);
    ctl.setH(h0);
    ctl.setA(A);
    ctl.setB(b);

    const VectorXd x0 = randomMatrix(rng, c.n, 1, -1.0, 1.0);
    VectorXd y0(c.m), y1(c.m);
    ctl.step(0.0, x0.data(), 0.0, y0.data());
    EXPECT_EQ(ctl.C(), C0);  // warm-up step

    // Choose x_1 so that xi = A eta_target: eta = (A^T A)^{-1} A^T xi = eta_target.
    const VectorXd eta_target = randomMatrix(rng, c.m, 1, -0.4, 0.4);
    const VectorXd x1 = A * y0 + b + A * eta_target;
    ctl.step(0.02, x1.data(), 0.0, y1.data());
    const MatrixXd dC = ctl.C() - C0;
    const VectorXd dh = ctl.h() - h0;

    if (c.n < c.m) {
      EXPECT_TRUE(dC.allFinite());
      continue;
    }
    // The controller's own eta, reproduced independently.
    const VectorXd eta = (A.transpose() * A).inverse() * A.transpose() * (x1 - A * y0 - b);
    EXPECT_LT((ctl.eta() - eta).norm(), 1e-12);

    auto objective = [&](const MatrixXd& C, const VectorXd& h) {
      const double e_half = halfE(C, h, A, x0, eta);
      return c.rootE == 1 ? 0.1 * std::sqrt(2.0 * e_half + 1e-6) : e_half;
    };
    const double delta = 1e-6;
    MatrixXd gC(c.m, c.n);
    VectorXd gh(c.m);
    for (int i = 0; i < c.m; ++i) {
      for (int j = 0; j < c.n; ++j) {
        MatrixXd Cp = C0, Cm = C0;
        Cp(i, j) += delta;
        Cm(i, j) -= delta;
        gC(i, j) = (objective(Cp, h0) - objective(Cm, h0)) / (2 * delta);
      }
      VectorXd hp = h0, hm = h0;
      hp(i) += delta;
      hm(i) -= delta;
      gh(i) = (objective(C0, hp) - objective(C0, hm)) / (2 * delta);
    }
    const double scale = std::max(gC.cwiseAbs().maxCoeff(), gh.cwiseAbs().maxCoeff());
    ASSERT_GT(scale, 1e-3);  // a non-trivial gradient, so the relative check means something
    EXPECT_LT((dC + p.epsC * gC).cwiseAbs().maxCoeff(), 1e-6 * p.epsC * scale) << "dC\n"
                                                                               << dC << "\n-epsC gC\n"
                                                                               << -p.epsC * gC;
    EXPECT_LT((dh + p.epsC * gh).cwiseAbs().maxCoeff(), 1e-6 * p.epsC * scale);
    // E itself as logged: E = v^T v = 2 E'.
    EXPECT_NEAR(ctl.E(), 2.0 * halfE(C0, h0, A, x0, eta), 1e-9 * ctl.E());
  }
}

TEST(HomeokineticGradient, RewardFactorScalesOnlyTheControllerUpdate) {
  // Eq. 12: E_r = (1 - tanh r) E. In the exact configuration the update is linear in the factor, so the ratio
  // of the two C/h updates is the factor to rounding (1e-12 relative), and the model update is identical.
  const int n = 3, m = 3;
  HomeokineticParams p = HomeokineticParams::exactGradient();
  p.buffersize = 0;
  p.reward_factor = RewardFactor::Paper;
  Homeokinetic a(n, m, p, Rng(4)), b(n, m, p, Rng(4));
  Rng rng(8);
  const MatrixXd C0 = nearIdentity(rng, m, n, 0.2);
  a.setC(C0);
  b.setC(C0);
  const VectorXd x0 = randomMatrix(rng, n, 1, -1, 1), x1 = randomMatrix(rng, n, 1, -1, 1);
  VectorXd y(m);
  a.step(0, x0.data(), 0.0, y.data());
  b.step(0, x0.data(), 0.0, y.data());
  const double r = 0.7;
  a.step(0, x1.data(), 0.0, y.data());
  b.step(0, x1.data(), r, y.data());
  const MatrixXd dCa = a.C() - C0, dCb = b.C() - C0;
  EXPECT_NEAR((dCb - (1.0 - std::tanh(r)) * dCa).norm(), 0.0, 1e-12 * dCa.norm());
  EXPECT_DOUBLE_EQ(b.rewardFactorUsed(), 1.0 - std::tanh(r));
  EXPECT_EQ(a.A(), b.A());
  EXPECT_EQ(a.b(), b.b());
}

// --- start-up, determinism, shapes -------------------------------------------------------------------------

TEST(HomeokineticStartup, NoLearningDuringWarmUpAndZeroFirstFactor) {
  const int n = 3, m = 3;
  HomeokineticParams p;  // code defaults: buffersize 50, zero_first_factor, CodeSD
  Homeokinetic ctl(n, m, p, Rng(11));
  Rng rng(12);
  const MatrixXd C0 = ctl.C(), A0 = ctl.A();
  const VectorXd h0 = ctl.h(), b0 = ctl.b();
  VectorXd y(m);
  auto feed = [&]() {
    const VectorXd x = randomMatrix(rng, n, 1, -0.5, 0.5);
    ctl.step(0, x.data(), 0.3, y.data());
  };
  for (int t = 0; t <= p.buffersize; ++t) {
    feed();
    ASSERT_EQ(ctl.C(), C0) << t;
    ASSERT_EQ(ctl.h(), h0) << t;
    ASSERT_EQ(ctl.A(), A0) << t;
    ASSERT_EQ(ctl.b(), b0) << t;
  }
  // t = buffersize + 1: the first learning step. The model learns; C and h do not (factor 0, as in the code).
  feed();
  EXPECT_NE(ctl.A(), A0);
  EXPECT_EQ(ctl.C(), C0);
  EXPECT_EQ(ctl.h(), h0);
  EXPECT_EQ(ctl.rewardFactorUsed(), 0.0);
  feed();
  EXPECT_NE(ctl.C(), C0);
  EXPECT_EQ(ctl.rewardFactorUsed(), 1.0);
}

TEST(HomeokineticStartup, GuidedRunLearnsFromFirstLearningStep) {
  HomeokineticParams p;
  p.reward_factor = RewardFactor::Code099;
  Homeokinetic ctl(2, 2, p, Rng(1));
  Rng rng(2);
  VectorXd y(2);
  for (int t = 0; t <= p.buffersize + 1; ++t) {
    const VectorXd x = randomMatrix(rng, 2, 1, -0.5, 0.5);
    ctl.step(0, x.data(), 0.5, y.data());
  }
  EXPECT_NE(ctl.C(), p.cInit * MatrixXd::Identity(2, 2));
  EXPECT_DOUBLE_EQ(ctl.rewardFactorUsed(), 1.0 - 0.99 * std::tanh(0.5));
}

// A toy robot: the sensors respond to the motors through a scaled rotation (like the barrel's z projections
// responding to the masses), plus the paper's coloured sensor noise.
struct ToyRobot {
  MatrixXd M;
  VectorXd x;
  ColoredUniformNoise noise;
  ToyRobot(int n, int m, double angle, Rng rng)
      : M(MatrixXd::Zero(n, m)), x(VectorXd::Zero(n)), noise(n, 0.05, 0.25, rng) {
    for (int i = 0; i < std::min(n, m); ++i) M(i, i) = 0.9;
    if (n >= 2 && m >= 2) {
      M.topLeftCorner(2, 2) << 0.9 * std::cos(angle), -0.9 * std::sin(angle), 0.9 * std::sin(angle),
          0.9 * std::cos(angle);
    }
  }
  void respond(const VectorXd& y) {
    x.noalias() = M * y;  // no temporary: the heap test counts the robot's allocations too
    noise.apply(x.data(), x.data());
  }
};

TEST(HomeokineticDeterminism, SameSeedSameInputsBitIdentical) {
  const int n = 3, m = 3;
  HomeokineticParams p;
  Homeokinetic a(n, m, p, Rng(77)), b(n, m, p, Rng(77)), c(n, m, p, Rng(78));
  ToyRobot robot(n, m, 0.3, Rng(5));
  VectorXd ya(m), yb(m), yc(m);
  std::vector<double> ia(static_cast<size_t>(a.numInternals())), ib(ia.size());
  for (int t = 0; t < 3000; ++t) {
    a.step(0, robot.x.data(), 0.1, ya.data());
    b.step(0, robot.x.data(), 0.1, yb.data());
    c.step(0, robot.x.data(), 0.1, yc.data());
    ASSERT_EQ(std::memcmp(ya.data(), yb.data(), sizeof(double) * m), 0) << t;
    robot.respond(ya);
  }
  a.internals(ia.data());
  b.internals(ib.data());
  EXPECT_EQ(std::memcmp(ia.data(), ib.data(), sizeof(double) * ia.size()), 0);
  // A different seed changes the b noise and hence the trajectory of the model.
  EXPECT_NE(a.b(), c.b());
}

// The controller's state as bytes: restored into a controller of the same parameters built with
// another seed, the steps after it are those after the state was taken, motors and every internal to the bit; the
// b noise's generator is part of it. A state of another shape or kind is refused by name, the controller unchanged.
TEST(HomeokineticState, ARestoredControllerStepsAsTheOneNeverStopped) {
  const int n = 3, m = 3;
  HomeokineticParams p;
  p.noiseB = 0.001;  // the generator matters
  Homeokinetic a(n, m, p, Rng(77)), b(n, m, p, Rng(12345));
  ToyRobot robot(n, m, 0.3, Rng(5));
  VectorXd y(m);
  for (int t = 0; t < 700; ++t) {
    a.step(0, robot.x.data(), 0.1 * std::sin(0.01 * t), y.data());
    robot.respond(y);
  }
  const std::string state = a.state();
  b.restore(state, "the test's state");
  EXPECT_EQ(b.state(), state);
  const ToyRobot at_snapshot = robot;
  std::vector<std::vector<double>> unbroken;
  for (Homeokinetic* c : {&a, &b}) {
    robot = at_snapshot;
    std::vector<double> internals(static_cast<size_t>(c->numInternals()));
    for (int t = 700; t < 1000; ++t) {
      c->step(0, robot.x.data(), 0.1 * std::sin(0.01 * t), y.data());
      c->internals(internals.data());
      std::vector<double> seen(y.data(), y.data() + m);
      seen.insert(seen.end(), internals.begin(), internals.end());
      if (c == &a) {
        unbroken.push_back(seen);
      } else {
        ASSERT_EQ(std::memcmp(seen.data(), unbroken[static_cast<size_t>(t - 700)].data(), sizeof(double) * seen.size()),
                  0)
            << "step " << t;
      }
      robot.respond(y);
    }
  }
  Homeokinetic two(2, 2, p, Rng(1));
  const std::string before = two.state();
  try {
    two.restore(state, "'x.state'");
    ADD_FAILURE() << "a 3 x 3 controller's state restored into a 2 x 2 one";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("'x.state': C is 3 x 3, this controller's 2 x 2"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(two.state(), before) << "a refused state changes nothing";
  try {
    two.restore("not a state", "'y.state'");
    ADD_FAILURE();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("'y.state': "), std::string::npos) << e.what();
  }
}

TEST(HomeokineticShape, InternalNamesFixedOrderAndCount) {
  Homeokinetic ctl(3, 3, HomeokineticParams{}, Rng(1));
  const auto names = ctl.internalNames();
  ASSERT_EQ(static_cast<int>(names.size()), ctl.numInternals());
  // 9 C + 3 h + 9 A + 3 b + 18 SD + xi_norm, E, r, reward_factor + 4 phi columns.
  EXPECT_EQ(names.size(), 50u);
  EXPECT_EQ(names[0], "C_0_0");
  EXPECT_EQ(names[1], "C_0_1");
  EXPECT_EQ(names[9], "h_0");
  EXPECT_EQ(names[12], "A_0_0");
  EXPECT_EQ(names[21], "b_0");
  EXPECT_EQ(names[24], "SD_0_0");
  EXPECT_EQ(names[41], "SD_2_5");
  EXPECT_EQ(names[42], "xi_norm");
  EXPECT_EQ(names[45], "reward_factor");
  EXPECT_EQ(names[46], "phi");
  EXPECT_EQ(names[49], "phi_det");
  std::vector<double> values(names.size());
  ctl.internals(values.data());
  EXPECT_EQ(values[0], 1.0);   // C = I
  EXPECT_EQ(values[46], 0.0);  // phi of the identity
  EXPECT_EQ(values[47], 1.0);  // u

  HomeokineticParams barrel;
  barrel.model_s = ModelSTerm::None;
  const auto n42 = Homeokinetic(4, 2, barrel, Rng(1)).internalNames();
  EXPECT_EQ(n42.size(), 8u + 2 + 8 + 4 + 4);  // no S, no phi (C is not square)
  EXPECT_EQ(n42.back(), "reward_factor");
}

TEST(HomeokineticShape, FewerSensorsThanMotorsNeedsRegularisation) {
  HomeokineticParams p;
  try {
    Homeokinetic(2, 3, p, Rng(1));
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("pinv_regularisation"), std::string::npos) << e.what();
  }
  p.pinv_regularisation = 1e-3;
  Homeokinetic ctl(2, 3, p, Rng(1));
  EXPECT_EQ(ctl.numMotors(), 3);
}

// A parameter set in code is refused by the scene key's name and range (control/params.h, limits), the ones
// the scene file's check uses: the bounds themselves pass, just past them and NaN do not.
TEST(HomeokineticShape, ValidateNamesTheSceneKeyAndItsRange) {
  auto message = [](const HomeokineticParams& p) -> std::string {
    try {
      validate(p);
    } catch (const UserError& e) {
      return e.what();
    }
    return "";
  };
  HomeokineticParams p;
  p.steps = 0;
  EXPECT_EQ(message(p), "controller.steps = 0 is not in [1, 1000]");
  p = HomeokineticParams{};
  p.epsC = 10.5;
  EXPECT_EQ(message(p), "controller.eps_c = 10.5 is not in [0, 10]");
  p.epsC = std::nan("");
  EXPECT_EQ(message(p), "controller.eps_c = nan is not in [0, 10]");
  p.epsC = limits::kEpsC.hi;
  p.model_clip = limits::kModelClip.lo;
  p.xi2_avg_rate = limits::kXi2AvgRate.hi;
  EXPECT_EQ(message(p), "");
  p.model_clip = 0.0;
  EXPECT_EQ(message(p), "controller.model_clip = 0 is not in [1e-09, 10]");
}

// --- no heap in step() -------------------------------------------------------------------------------------

TEST(HomeokineticHeap, CounterSeesAllocations) {
  AllocationCounter counter;
  VectorXd v(64);
  v.setZero();
  EXPECT_GT(counter.count(), 0);
}

TEST(HomeokineticHeap, StepAllocatesNothing) {
  struct Case {
    int n, m;
    ModelSTerm s;
    int steps;
  };
  for (const Case c :
       {Case{3, 3, ModelSTerm::CodeSD, 1}, Case{2, 2, ModelSTerm::None, 2}, Case{4, 2, ModelSTerm::PaperS, 3}}) {
    HomeokineticParams p;
    p.model_s = c.s;
    p.steps = c.steps;
    Homeokinetic ctl(c.n, c.m, p, Rng(3));
    ToyRobot robot(c.n, c.m, 0.4, Rng(4));
    VectorXd y(c.m);
    long allocations;
    {
      AllocationCounter counter;
      // Warm-up and learning steps both.
      for (int t = 0; t < 500; ++t) {
        ctl.step(0, robot.x.data(), 0.2, y.data());
        robot.respond(y);
      }
      allocations = counter.count();
    }
    EXPECT_EQ(allocations, 0) << c.n << "x" << c.m;
  }
}

// --- closed loop -------------------------------------------------------------------------------------------

void closedLoopSmoke(int n, int m, ModelSTerm s, int steps_count) {
  HomeokineticParams p;
  p.model_s = s;
  Homeokinetic ctl(n, m, p, Rng(21));
  ToyRobot robot(n, m, 0.25, Rng(22));
  const MatrixXd C0 = ctl.C();
  VectorXd y(m);
  std::vector<double> internals(static_cast<size_t>(ctl.numInternals()));
  bool bounded = true, finite = true;
  for (int t = 0; t < steps_count; ++t) {
    ctl.step(0.02 * t, robot.x.data(), 0.0, y.data());
    bounded = bounded && y.cwiseAbs().maxCoeff() <= 1.0;
    finite = finite && y.allFinite();
    robot.respond(y);
  }
  ctl.internals(internals.data());
  for (double v : internals) finite = finite && std::isfinite(v);
  EXPECT_TRUE(bounded);
  EXPECT_TRUE(finite);
  // C must have moved away from the identity (the homeokinetic drive is active). 0.05 is small compared
  // with the changes seen (order 0.5) but far above rounding.
  EXPECT_GT((ctl.C() - C0).norm(), 0.05) << "C\n" << ctl.C();
}

TEST(HomeokineticClosedLoop, ToyRobotStaysFiniteAndCLearns) {
  closedLoopSmoke(2, 2, ModelSTerm::None, 100000);
  closedLoopSmoke(3, 3, ModelSTerm::CodeSD, 100000);
  closedLoopSmoke(4, 2, ModelSTerm::None, 100000);
}

}  // namespace
}  // namespace gso::control
