// The parameters of src/control as plain structs, with their defaults: the one place a default is written
// (src/scene registers every field with unit, range and description, and never repeats a value). This header
// includes nothing but the standard library, so the scene module can bind these fields without depending on
// the controller classes, Eigen or anything else of src/control.
#pragma once

#include <vector>

namespace gso::control {

// How a reward r scales the controller's C/h update (Eq. 12 multiplies the time-loop error E).
enum class RewardFactor {
  None,           // no guidance: factor 1 whatever r is (the controller then ignores r)
  Paper,          // Eq. 12: 1 - tanh(r), in (0, 2)
  Code099,        // HEAD InvertMotorNStep::setReinforcement: 1 - 0.99 tanh(r), in (0.01, 1.99), never 0
  Code095Linear,  // the header comment of the same file: 1 - 0.95 r, for r already squashed to [-1, 1]
};

// A numeric parameter's scene key and closed range, written once: the scene registers the key with it
// (src/scene/scene_params.cpp), and the controller and the reward refuse a struct built in code that leaves it
// (validate in homeokinetic.h and reward.h), so that both name the same key and the same bounds.
struct Limit {
  const char* key;
  double lo, hi;
};

namespace limits {
inline constexpr Limit kRewardScale{"reward.scale", 1e-6, 1e6};
inline constexpr Limit kRewardOffset{"reward.offset", -1e6, 1e6};
inline constexpr Limit kEpsC{"controller.eps_c", 0.0, 10.0};
inline constexpr Limit kEpsA{"controller.eps_a", 0.0, 10.0};
inline constexpr Limit kCInit{"controller.c_init", -10.0, 10.0};
inline constexpr Limit kBufferSize{"controller.buffer_size", 0, 100000};
inline constexpr Limit kFactorB{"controller.factor_b", 0.0, 10.0};
inline constexpr Limit kNoiseB{"controller.noise_b", 0.0, 1.0};
inline constexpr Limit kXi2AvgRate{"controller.xi2_avg_rate", 1e-9, 1.0};
inline constexpr Limit kXi2AvgInit{"controller.xi2_avg_init", 0.0, 1e6};
// A clip of 0 would stop the model learning: the smallest clip is positive.
inline constexpr Limit kModelClip{"controller.model_clip", 1e-9, 10.0};
inline constexpr Limit kOutlierFactor{"controller.outlier_factor", 1.0, 1e6};
// The upper bound only guards against a typo allocating a huge history ring.
inline constexpr Limit kSteps{"controller.steps", 1, 1000};
inline constexpr Limit kEtaClip{"controller.eta_clip", 1e-6, 100.0};
inline constexpr Limit kRegularisation{"controller.regularisation", 0.0, 1.0};
inline constexpr Limit kVClip{"controller.v_clip", 1e-6, 100.0};
inline constexpr Limit kRootE{"controller.root_e", 0, 3};
inline constexpr Limit kLogaE{"controller.loga_e", 0, 3};
inline constexpr Limit kPinvRegularisation{"controller.pinv_regularisation", 0.0, 1.0};
inline constexpr Limit kSquashSize{"controller.squashsize", 1e-9, 10.0};
}  // namespace limits

struct RewardParams {
  enum class Type {
    None,   // no guidance: r = 0 (paper Sec. 4 and the unrewarded runs of Sec. 5)
    Speed,  // Sec. 5.1: r = |v| / scale - offset, v the shell's linear velocity [m/s]
    Spin,   // Sec. 5.2: r = |omega_z| / scale - offset, omega_z the world-vertical angular velocity [rad/s]
  };
  Type type = Type::None;
  // Divisor of the observable [m/s or rad/s], > 0. Paper: 3 for both rewards. The April-2007 speed code
  // used 4 (with squash = true).
  double scale = 3.0;
  // Subtracted after scaling (dimensionless). Paper and code: 1, so that r is about 0 at typical speeds.
  double offset = 1.0;
  // Extra tanh around the reward, as in the April-2007 speed code (reinforcement/main.cpp:
  // tanh(|v|/4 - 1)). Paper: false.
  bool squash = false;
};

// Coloured uniform noise added to the sensors the controller sees (noise.h has the process and its statistics).
struct NoiseParams {
  double strength = 0.05;  // s: U(-s, s) per step (sphere experiment 0.05; Dec-2006 barrel 0.03; 0 = off)
  double tau = 0.25;       // colour: m <- m + sqrt(tau) U(-s, s) - tau m (sphere 0.25; Dec-2006 barrel 0.05)
};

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
  // its 2007 experiment programs, docs/model.md §5 and §7; "paper" = the ECAL 2007 text).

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

// Every parameter with a scene key and a range, with where its value is: the one list by which validate()
// checks a struct built in code, and against which a test checks the scene's ranges (tests/scene).
template <class P>
struct Bounded {
  Limit limit;
  double (*value)(const P&);
};
inline constexpr Bounded<RewardParams> kRewardBounds[] = {
    {limits::kRewardScale, [](const RewardParams& p) { return p.scale; }},
    {limits::kRewardOffset, [](const RewardParams& p) { return p.offset; }},
};
inline constexpr Bounded<HomeokineticParams> kHomeokineticBounds[] = {
    {limits::kEpsC, [](const HomeokineticParams& p) -> double { return p.epsC; }},
    {limits::kEpsA, [](const HomeokineticParams& p) -> double { return p.epsA; }},
    {limits::kCInit, [](const HomeokineticParams& p) -> double { return p.cInit; }},
    {limits::kBufferSize, [](const HomeokineticParams& p) -> double { return p.buffersize; }},
    {limits::kFactorB, [](const HomeokineticParams& p) -> double { return p.factorB; }},
    {limits::kNoiseB, [](const HomeokineticParams& p) -> double { return p.noiseB; }},
    {limits::kXi2AvgRate, [](const HomeokineticParams& p) -> double { return p.xi2_avg_rate; }},
    {limits::kXi2AvgInit, [](const HomeokineticParams& p) -> double { return p.xi2_avg_init; }},
    {limits::kModelClip, [](const HomeokineticParams& p) -> double { return p.model_clip; }},
    {limits::kOutlierFactor, [](const HomeokineticParams& p) -> double { return p.outlier_factor; }},
    {limits::kSteps, [](const HomeokineticParams& p) -> double { return p.steps; }},
    {limits::kEtaClip, [](const HomeokineticParams& p) -> double { return p.eta_clip; }},
    {limits::kRegularisation, [](const HomeokineticParams& p) -> double { return p.regularisation; }},
    {limits::kVClip, [](const HomeokineticParams& p) -> double { return p.v_clip; }},
    {limits::kRootE, [](const HomeokineticParams& p) -> double { return p.rootE; }},
    {limits::kLogaE, [](const HomeokineticParams& p) -> double { return p.logaE; }},
    {limits::kSquashSize, [](const HomeokineticParams& p) -> double { return p.squashsize; }},
    {limits::kPinvRegularisation, [](const HomeokineticParams& p) -> double { return p.pinv_regularisation; }},
};

// What closes the loop, and the parameters of each kind of controller.
enum class ControllerType { Constant, Sine, Homeokinetic };

struct ControllerParams {
  ControllerType type = ControllerType::Sine;
  std::vector<double> motors{0.0, 0.0, 0.0};       // constant: the motor values y, one per motor
  std::vector<double> amplitude{0.8, 0.8, 0.8};    // sine: per motor
  std::vector<double> frequency{0.25, 0.15, 0.2};  // sine: [Hz] per motor
  std::vector<double> phase{0.0, 1.0, 2.0};        // sine: [rad] per motor
  HomeokineticParams homeokinetic;
  // The form of guidance (Eq. 12) a guided run uses; homeokinetic.reward_factor, the factor in force, is
  // derived from it and from the reward (None without a reward) when the controller is built.
  RewardFactor reward_factor = RewardFactor::Paper;
};

}  // namespace gso::control
