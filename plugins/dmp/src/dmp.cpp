// Plugin "dmp" (kind movement-primitive): the discrete dynamical movement primitive of Ijspeert
// et al. 2013, as specified in method.md §6 with the §10 fixes as defaults (paper Eqs. 30-35).
//
// Per dimension j, with phase x and time-normalised velocity z:
//   tau z' = alpha_z (beta_z (g - y) - z) + f(x),   tau y' = z,   tau x' = -alpha_x x,  x(0) = 1
//   f(x)   = (sum_i psi_i(x) w_i / sum_i psi_i(x)) x a_j,   psi_i(x) = exp(-h_i (x - c_i)^2)
// where a_j is the amplitude: g_j - y0_j ("per-dimension"), the scalar |g - y0| ("uniform") or 1
// ("none"); an amplitude below 1e-6 of the demonstration's extent is replaced by 1 (the guard of
// method.md §6: that dimension then does not scale spatially).
//
// Learning (vectorised, no per-sample work: the products Psi^T (x . F) and Psi^T x^2 of the T x N
// activations, accumulated one basis column at a time so Psi is never stored; each column is
// evaluated only over its span, the samples where it can change the sums, see Dmp::activation):
// velocities and accelerations of the demo are the derivatives of the quadratic through each sample
// and its two neighbours (the first and last three samples at the ends: velocity second-order
// accurate everywhere, the end accelerations equal their neighbours'); f_target = tau^2 y'' -
// alpha_z (beta_z (g - y) - tau y'); LWR per basis: w_i = sum_t s_t psi_i f_t / sum_t s_t^2 psi_i with
// s_t = x_t a_j.
//
// Rollout: the canonical system is solved in closed form, x(t) = exp(-alpha_x t / tau), so the
// forcing term of every integration point is tabulated the same way before integrating; the linear
// transformation system is then integrated per dimension by semi-implicit Euler or RK4. The table
// of the demonstration's own duration and step (before the amplitude, which is the only part a new
// start or goal changes) is made once at learning, so a rollout at that timing - the reproduction
// and a generalisation to a new start and goal - only integrates.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/movement_primitive.hpp"
#include "inklearn/core/params.hpp"
#include "inklearn/core/plugin.hpp"
#include "inklearn/simd/clones.hpp"
#include "inklearn/simd/exp.hpp"

namespace {

using inklearn::ParamSpec;
using inklearn::ParamType;

constexpr double kGuardRelative = 1e-6;     // amplitude guard, relative to the demo's extent
constexpr double kMaxRolloutSteps = 1e7;    // refuses rollouts that would not fit in memory
constexpr double kMinLogActivation = -500;  // floor of log psi_i (see Dmp::activation)
// log of a relative size below half an ulp of a double (e^-40 = 4.2e-18 < 2^-54): activations
// that much below a sum's smallest possible value do not change it (see Dmp::activation).
constexpr double kLogNegligible = -40;
// psi_i where the exponent is at the floor. The activations' exp (simd::exp_nonpositive) and
// std::exp agree on it (a test checks), so a floored activation counted with this value is the
// same as one evaluated.
const double kMinActivation = std::exp(kMinLogActivation);

}  // namespace

// External linkage keeps the SIMD clones dispatched (inklearn/simd/clones.hpp).
namespace inklearn::dmp_plugin {

/// psi[k] = exp(max(-h (x[k] - c)^2, kMinLogActivation)) for k < n, in one vectorised pass
/// (simd::exp_nonpositive: within 1 ulp of std::exp).
INKLEARN_SIMD_CLONES
void activations(const double* x, Eigen::Index n, double c, double h, double* __restrict psi) {
  for (Eigen::Index k = 0; k < n; ++k) {
    const double d = x[k] - c;
    const double e = -h * (d * d);
    psi[k] = simd::exp_nonpositive(e < kMinLogActivation ? kMinLogActivation : e);
  }
}

}  // namespace inklearn::dmp_plugin

namespace {

constexpr ParamSpec kParams[] = {
    {"n_basis", ParamType::kInteger, "80", 2, 10000, nullptr, false,
     "Number of Gaussian basis functions per dimension; more reproduces the demonstration more "
     "closely (method.md §10: 80 gives < 0.5 % error, 150 < 0.25 %)."},
    {"alpha_z", ParamType::kNumber, "25", 1e-3, 1e4, nullptr, false,
     "Damping gain of the transformation system (per unit of normalised time t / tau); larger "
     "pulls harder towards the goal."},
    {"beta_z", ParamType::kNumber, "0", 0, 1e4, nullptr, false,
     "Spring gain of the transformation system; 0 means alpha_z / 4 (critical damping)."},
    {"alpha_x", ParamType::kNumber, "0", 0, 1e4, nullptr, false,
     "Decay rate of the canonical system tau x' = -alpha_x x; 0 means alpha_z / 3."},
    {"width_scale", ParamType::kNumber, "1", 1e-3, 1e3, nullptr, false,
     "Basis widths are h_i = width_scale / (c_{i+1} - c_i)^2 (h_N = h_{N-1}); larger gives narrower, "
     "less overlapping basis functions."},
    {"amplitude", ParamType::kEnum, "\"uniform\"", 0, 0, "per-dimension|uniform|none", false,
     "Scaling of the forcing term: 'uniform' by the scalar |g - y0| so a new start/goal scales the shape "
     "uniformly (method.md §10), 'per-dimension' by g_j - y0_j (Ijspeert 2013), 'none' by 1."},
    {"initial_velocity", ParamType::kEnum, "\"demo\"", 0, 0, "demo|rest", false,
     "Initial state z(0): 'demo' starts at the demonstration's velocity, z(0) = tau y_d'(0) (method.md "
     "§10), 'rest' starts at z(0) = 0."},
    {"integrator", ParamType::kEnum, "\"euler\"", 0, 0, "euler|rk4", false,
     "Integration of the transformation system: semi-implicit Euler or classic fourth-order Runge-Kutta "
     "(the canonical system is solved in closed form)."},
    {"substeps", ParamType::kInteger, "1", 1, 1000, nullptr, false,
     "Integration steps per output step (each step is dt / substeps); more is more accurate and slower. Raised "
     "where a rollout needs it to stay stable: at least alpha_z dt / tau (a demonstration of few steps)."},
};

enum class Amplitude { kPerDimension, kUniform, kNone };
enum class Integrator { kEuler, kRk4 };

Amplitude parse_amplitude(const std::string& s) {
  if (s == "per-dimension") return Amplitude::kPerDimension;
  if (s == "uniform") return Amplitude::kUniform;
  return Amplitude::kNone;
}

const char* amplitude_name(Amplitude a) {
  switch (a) {
    case Amplitude::kPerDimension:
      return "per-dimension";
    case Amplitude::kUniform:
      return "uniform";
    case Amplitude::kNone:
      return "none";
  }
  return "none";
}

std::vector<double> to_vector(const Eigen::Ref<const Eigen::VectorXd>& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

/// Derivatives of the quadratic through each sample and its neighbours (rows of y are samples).
void three_point_derivatives(const Eigen::VectorXd& t, const Eigen::MatrixXd& y, Eigen::MatrixXd& vel,
                             Eigen::MatrixXd& acc) {
  const Eigen::Index n = y.rows(), m = n - 2;
  // Spacing before (h1) and after (h2) each interior sample 1..n-2.
  const Eigen::ArrayXd h1 = t.segment(1, m) - t.head(m);
  const Eigen::ArrayXd h2 = t.tail(m) - t.segment(1, m);
  const Eigen::ArrayXd h12 = h1 + h2;
  const auto ya = y.topRows(m).array(), yb = y.middleRows(1, m).array(), yc = y.bottomRows(m).array();
  vel.resize(n, y.cols());
  acc.resize(n, y.cols());
  vel.middleRows(1, m) =
      (ya.colwise() * (-h2 / (h1 * h12)) + yb.colwise() * ((h2 - h1) / (h1 * h2)) + yc.colwise() * (h1 / (h2 * h12)))
          .matrix();
  acc.middleRows(1, m) =
      (ya.colwise() * (2.0 / (h1 * h12)) - yb.colwise() * (2.0 / (h1 * h2)) + yc.colwise() * (2.0 / (h2 * h12)))
          .matrix();
  // Ends: the quadratics of the first and last interior samples, differentiated at the end points.
  {
    const double a = h1[0], b = h2[0], ab = a + b;
    vel.row(0) = -(2 * a + b) / (a * ab) * y.row(0) + ab / (a * b) * y.row(1) - a / (b * ab) * y.row(2);
    acc.row(0) = acc.row(1);
  }
  {
    const double a = h1[m - 1], b = h2[m - 1], ab = a + b;
    vel.row(n - 1) = b / (a * ab) * y.row(n - 3) - ab / (a * b) * y.row(n - 2) + (a + 2 * b) / (b * ab) * y.row(n - 1);
    acc.row(n - 1) = acc.row(n - 2);
  }
}

class Dmp final : public inklearn::MovementPrimitive {
 public:
  explicit Dmp(const inklearn::Params& p)
      : n_basis_(static_cast<int>(p.integer("n_basis"))),
        alpha_z_(p.number("alpha_z")),
        beta_z_(p.number("beta_z") > 0 ? p.number("beta_z") : alpha_z_ / 4.0),
        alpha_x_(p.number("alpha_x") > 0 ? p.number("alpha_x") : alpha_z_ / 3.0),
        amplitude_(parse_amplitude(p.string("amplitude"))),
        demo_velocity_(p.string("initial_velocity") == "demo"),
        integrator_(p.string("integrator") == "rk4" ? Integrator::kRk4 : Integrator::kEuler),
        substeps_(static_cast<int>(p.integer("substeps"))),
        width_scale_(p.number("width_scale")) {
    // Centres equally spaced in time, c_i = exp(-alpha_x (i-1)/(N-1)); h_i = s / (c_{i+1} - c_i)^2.
    centres_ = (-alpha_x_ * Eigen::ArrayXd::LinSpaced(n_basis_, 0.0, 1.0)).exp();
    widths_.resize(n_basis_);
    widths_.head(n_basis_ - 1) = width_scale_ / (centres_.tail(n_basis_ - 1) - centres_.head(n_basis_ - 1)).square();
    widths_[n_basis_ - 1] = widths_[n_basis_ - 2];
  }

 protected:
  void do_learn(const inklearn::Trajectory& demo, const inklearn::RunContext&) override {
    const Eigen::Index n = demo.steps(), d = demo.dim();
    t0_ = demo.time[0];
    const Eigen::VectorXd t = demo.time.array() - t0_;
    tau_ = t[n - 1];
    dt_ = tau_ / static_cast<double>(n - 1);
    const Eigen::MatrixXd& y = demo.position;
    y0_ = y.row(0).transpose();
    goal_ = y.row(n - 1).transpose();
    extent_ = (y.colwise().maxCoeff() - y.colwise().minCoeff()).maxCoeff();

    Eigen::MatrixXd vel, acc;
    three_point_derivatives(t, y, vel, acc);
    // f_target = tau^2 y'' - alpha_z (beta_z (g - y) - tau y')   (Eq. 35, with tau)
    const Eigen::MatrixXd f_target =
        (tau_ * tau_) * acc - alpha_z_ * (beta_z_ * ((-y).rowwise() + goal_.transpose()) - tau_ * vel);

    // The guard: an amplitude below 1e-6 of the extent (start == goal in that dimension, or a
    // closed curve for 'uniform') is replaced by 1, and that dimension no longer scales spatially.
    amplitude_value_ = raw_amplitude(y0_, goal_);
    guarded_.assign(static_cast<std::size_t>(d), false);
    for (Eigen::Index j = 0; j < d; ++j)
      if (std::abs(amplitude_value_[j]) <= kGuardRelative * extent_) {
        amplitude_value_[j] = 1.0;
        guarded_[static_cast<std::size_t>(j)] = true;
      }
    const Eigen::ArrayXd x = (-alpha_x_ / tau_ * t.array()).exp();
    // LWR with s_t = x_t a_j: w_ij = sum_t x psi_i f / (a_j sum_t x^2 psi_i), i.e. the products
    // Psi^T (x . F) and Psi^T x^2, accumulated one basis column at a time (Psi is never stored).
    const Eigen::MatrixXd xf = (f_target.array().colwise() * x).matrix();
    const Eigen::VectorXd x2 = x.square().matrix();
    // Prefix sums of xf and x^2 (row k: the sum over samples 0..k-1): the samples outside a
    // basis' span all count as the floor e^-500, so they add the floor times their sum.
    Eigen::MatrixXd xf_before(n + 1, d);
    Eigen::VectorXd x2_before(n + 1);
    xf_before.row(0).setZero();
    x2_before[0] = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) {
      xf_before.row(k + 1) = xf_before.row(k) + xf.row(k);
      x2_before[k + 1] = x2_before[k] + x2[k];
    }
    Eigen::MatrixXd num(n_basis_, d);
    Eigen::ArrayXd den(n_basis_);
    Eigen::VectorXd psi(n);
    for (int i = 0; i < n_basis_; ++i) {
      const Span sp = activation(x, i, psi);
      const Eigen::Index len = sp.hi - sp.lo;
      num.row(i).noalias() = psi.segment(sp.lo, len).transpose() * xf.middleRows(sp.lo, len);
      num.row(i) += kMinActivation * (xf_before.row(sp.lo) + (xf_before.row(n) - xf_before.row(sp.hi)));
      den[i] = psi.segment(sp.lo, len).dot(x2.segment(sp.lo, len)) +
               kMinActivation * (x2_before[sp.lo] + (x2_before[n] - x2_before[sp.hi]));
    }
    // den > 0: every activation is at least e^-500. A basis far from every sample (many more
    // bases than samples) thus gets the unweighted least-squares weight, not 0/0.
    weights_ = (num.array().colwise() / den).rowwise() / amplitude_value_.transpose().array();
    z0_ = demo_velocity_ ? Eigen::VectorXd(tau_ * vel.row(0).transpose()) : Eigen::VectorXd::Zero(d);
    own_shape_.resize(0, 0);
    if (integration_steps(tau_, dt_) < kMaxRolloutSteps) own_shape_ = forcing_shape(tau_, dt_);
  }

  inklearn::Trajectory do_rollout(const inklearn::RolloutSpec& spec) const override {
    const Eigen::Index d = y0_.size();
    const Eigen::VectorXd start = spec.start.size() == 0 ? y0_ : spec.start;
    const Eigen::VectorXd goal = spec.goal.size() == 0 ? goal_ : spec.goal;
    if (start.size() != d || goal.size() != d)
      throw inklearn::ConfigError("dmp rollout: start has " + std::to_string(start.size()) + " and goal " +
                                  std::to_string(goal.size()) + " values, but the demonstration has " +
                                  std::to_string(d) + " dimensions");
    if (!std::isfinite(spec.dt))
      throw inklearn::ConfigError("dmp rollout: dt must be a finite number (<= 0 for the demonstration's step)");
    const double tau = tau_ * spec.time_scale;
    const double dt = spec.dt > 0 ? spec.dt : dt_;
    if (!(integration_steps(tau, dt) < kMaxRolloutSteps)) {
      std::ostringstream msg;
      msg << "dmp rollout: output step dt = " << dt << " over a duration of " << tau << " (time scale "
          << spec.time_scale << ") needs more than 1e7 integration steps (" << substeps_for(tau, dt)
          << " per output step: at least alpha_z dt / duration for a stable step); use a larger dt or time scale";
      throw inklearn::ConfigError(msg.str());
    }
    const Timing timing = timing_of(tau, dt);
    const Eigen::Index n = timing.n, m = timing.m;
    const double h = timing.h;

    // The new amplitude; dimensions guarded at learning keep amplitude 1 (no spatial scaling).
    Eigen::VectorXd amp = raw_amplitude(start, goal);
    for (Eigen::Index j = 0; j < d; ++j)
      if (guarded_[static_cast<std::size_t>(j)]) amp[j] = 1.0;

    // Forcing at every time the integrator evaluates it (see forcing_shape), times the amplitude.
    const bool rk4 = integrator_ == Integrator::kRk4;
    Eigen::ArrayXXd other_shape;  // for another timing than the demonstration's
    const Eigen::ArrayXXd& shape =
        tau == tau_ && dt == dt_ && own_shape_.size() > 0 ? own_shape_ : (other_shape = forcing_shape(tau, dt));
    const Eigen::ArrayXXd forcing = shape.rowwise() * amp.transpose().array();

    inklearn::Trajectory out;
    out.time = t0_ + dt * Eigen::ArrayXd::LinSpaced(n, 0.0, static_cast<double>(n - 1));
    out.position.resize(n, d);
    const double az = alpha_z_, bz = beta_z_, inv_tau = 1.0 / tau;
    for (Eigen::Index j = 0; j < d; ++j) {
      const double g = goal[j];
      const auto zdot = [&](double yy, double zz, double ff) { return (az * (bz * (g - yy) - zz) + ff) * inv_tau; };
      const double ratio = amp[j] / amplitude_value_[j];
      double yv = start[j], zv = z0_[j] * ratio;
      const double* f = &forcing(0, j);
      out.position(0, j) = yv;
      for (Eigen::Index s = 0; s < m; ++s) {
        if (rk4) {
          // y' = z / tau, z' = zdot(y, z, f); the forcing is tabulated at t, t + h/2 and t + h.
          const double k1y = zv * inv_tau;
          const double k1z = zdot(yv, zv, f[2 * s]);
          const double k2y = (zv + 0.5 * h * k1z) * inv_tau;
          const double k2z = zdot(yv + 0.5 * h * k1y, zv + 0.5 * h * k1z, f[2 * s + 1]);
          const double k3y = (zv + 0.5 * h * k2z) * inv_tau;
          const double k3z = zdot(yv + 0.5 * h * k2y, zv + 0.5 * h * k2z, f[2 * s + 1]);
          const double k4y = (zv + h * k3z) * inv_tau;
          const double k4z = zdot(yv + h * k3y, zv + h * k3z, f[2 * s + 2]);
          yv += h / 6.0 * (k1y + 2 * k2y + 2 * k3y + k4y);
          zv += h / 6.0 * (k1z + 2 * k2z + 2 * k3z + k4z);
        } else {  // semi-implicit Euler: z first, then y with the new z
          zv += h * zdot(yv, zv, f[s]);
          yv += h * zv * inv_tau;
        }
        if ((s + 1) % timing.substeps == 0) out.position((s + 1) / timing.substeps, j) = yv;
      }
    }
    return out;
  }

  nlohmann::json do_parameters() const override {
    nlohmann::json weights = nlohmann::json::array();
    for (Eigen::Index j = 0; j < weights_.cols(); ++j) weights.push_back(to_vector(weights_.col(j)));
    return {{"n_basis", n_basis_},
            {"centres", to_vector(centres_.matrix())},
            {"widths", to_vector(widths_.matrix())},
            {"weights", weights},
            {"gains", {{"alpha_z", alpha_z_}, {"beta_z", beta_z_}, {"alpha_x", alpha_x_}}},
            {"y0", to_vector(y0_)},
            {"g", to_vector(goal_)},
            {"tau", tau_},
            {"t0", t0_},
            {"dt", dt_},
            {"z0", to_vector(z0_)},
            {"amplitude",
             {{"mode", amplitude_name(amplitude_)}, {"value", to_vector(amplitude_value_)}, {"guarded", guarded_}}},
            {"integrator", integrator_ == Integrator::kRk4 ? "rk4" : "euler"},
            {"substeps", substeps_}};
  }

 private:
  /// Integration steps per output step of a rollout of duration tau at output step dt: the
  /// configured substeps, or more where a step of the transformation system would be unstable
  /// (alpha_z h / tau above 1: the damping term alone overshoots; a demonstration of a few steps).
  double substeps_for(double tau, double dt) const {
    return std::max(static_cast<double>(substeps_), std::ceil(alpha_z_ * dt / tau));
  }

  /// Integration steps of a rollout of duration tau at output step dt (timing_of's m, in double).
  double integration_steps(double tau, double dt) const {
    return std::max(1.0, std::round(tau / dt)) * substeps_for(tau, dt);
  }

  /// The grid of a rollout of duration tau at output step dt: n output points (at least 2), m
  /// integration steps of length h, `substeps` of them per output step (substeps_for; the callers
  /// have checked integration_steps against kMaxRolloutSteps).
  struct Timing {
    Eigen::Index n, m;
    double h;
    int substeps;
  };
  Timing timing_of(double tau, double dt) const {
    const Eigen::Index n = std::max<Eigen::Index>(2, static_cast<Eigen::Index>(std::round(tau / dt)) + 1);
    const int sub = static_cast<int>(substeps_for(tau, dt));
    return {n, (n - 1) * sub, dt / sub, sub};
  }

  /// The forcing term without the amplitude, (Psi w / Psi 1) x, at every time the integrator of a
  /// rollout of duration tau and output step dt evaluates it: the step starts (Euler) or starts,
  /// midpoints and ends (RK4); accumulated one basis column at a time.
  Eigen::ArrayXXd forcing_shape(double tau, double dt) const {
    const Timing timing = timing_of(tau, dt);
    const bool rk4 = integrator_ == Integrator::kRk4;
    const Eigen::Index n_eval = rk4 ? 2 * timing.m + 1 : timing.m;
    const double eval_step = rk4 ? 0.5 * timing.h : timing.h;
    const Eigen::ArrayXd x =
        (-alpha_x_ / tau * eval_step * Eigen::ArrayXd::LinSpaced(n_eval, 0.0, static_cast<double>(n_eval - 1))).exp();
    Eigen::MatrixXd weighted = Eigen::MatrixXd::Zero(n_eval, weights_.cols());
    Eigen::VectorXd total = Eigen::VectorXd::Zero(n_eval);
    Eigen::VectorXd psi(n_eval);
    // Each basis is evaluated over its span only; outside it, it counts as the floor e^-500 at
    // every sample, added through a difference table (row k changes the floor's sum from sample k on):
    // three updates per basis instead of one per sample.
    const Eigen::Index d = weights_.cols();
    Eigen::MatrixXd floor_step = Eigen::MatrixXd::Zero(n_eval + 1, d);
    Eigen::VectorXd floor_count = Eigen::VectorXd::Zero(n_eval + 1);
    for (int i = 0; i < n_basis_; ++i) {
      const Span sp = activation(x, i, psi);
      const Eigen::Index len = sp.hi - sp.lo;
      weighted.middleRows(sp.lo, len).noalias() += psi.segment(sp.lo, len) * weights_.row(i);
      total.segment(sp.lo, len) += psi.segment(sp.lo, len);
      for (const auto& [row, sign] : {std::pair{Eigen::Index{0}, 1.0}, {sp.lo, -1.0}, {sp.hi, 1.0}}) {
        floor_step.row(row) += sign * weights_.row(i);
        floor_count[row] += sign;
      }
    }
    Eigen::RowVectorXd floor_sum = Eigen::RowVectorXd::Zero(d);
    double floor_n = 0.0;
    for (Eigen::Index k = 0; k < n_eval; ++k) {
      floor_sum += floor_step.row(k);
      floor_n += floor_count[k];
      weighted.row(k) += kMinActivation * floor_sum;
      total[k] += kMinActivation * floor_n;
    }
    return weighted.array().colwise() * (x / total.array());
  }

  /// The samples [lo, hi) where a basis is evaluated; it weighs the floor e^-500 elsewhere.
  struct Span {
    Eigen::Index lo, hi;
  };

  /// Activation of basis i at the phases x (decreasing, as exp(-alpha_x t / tau) is):
  /// exp(-h_i (x - c_i)^2), clamped below at e^kMinLogActivation, so far-away bases weigh e^-500
  /// instead of underflowing (libm's slow path). Only the span where the activation can change a
  /// sum is evaluated, into psi's segment [lo, hi) (psi has x's size); the other samples count as
  /// the floor. A sum over samples (learning) is at least the basis' largest activation on x,
  /// e^top; a sum over bases (the forcing) at least e^-width_scale at every phase (the nearer of
  /// the two bases around it is within half the larger spacing). Activations below
  /// e^kLogNegligible times the smaller of the two leave every sum unchanged (up to its own
  /// rounding), so the span is the phases where the exponent is above cut = min(top,
  /// -width_scale) + kLogNegligible (at least the floor), found by binary search; its margin of 1 past cut keeps the
  /// samples at its edges below cut, so a phase misplaced by a rounding error changes nothing.
  Span activation(const Eigen::ArrayXd& x, int i, Eigen::VectorXd& psi) const {
    const double c = centres_[i], h = widths_[i];
    const double* first = x.data();
    const double* last = first + x.size();
    const Eigen::Index nearest = std::partition_point(first, last, [&](double v) { return v >= c; }) - first;
    double top = kMinLogActivation;
    for (const Eigen::Index k : {nearest - 1, nearest})
      if (k >= 0 && k < x.size()) top = std::max(top, -h * (x[k] - c) * (x[k] - c));
    const double cut = std::max(kMinLogActivation, std::min(top, -width_scale_) + kLogNegligible);
    const double r = std::sqrt((1.0 - cut) / h);
    // x decreasing: first the phases above c + r, then the span, then those below c - r.
    const Eigen::Index lo = std::partition_point(first, last, [&](double v) { return v >= c + r; }) - first;
    const Eigen::Index hi = std::partition_point(first + lo, last, [&](double v) { return v > c - r; }) - first;
    inklearn::dmp_plugin::activations(x.data() + lo, hi - lo, c, h, psi.data() + lo);
    return {lo, hi};
  }

  /// Raw forcing amplitude per dimension for a start and goal (before the guard).
  Eigen::VectorXd raw_amplitude(const Eigen::VectorXd& start, const Eigen::VectorXd& goal) const {
    switch (amplitude_) {
      case Amplitude::kPerDimension:
        return goal - start;
      case Amplitude::kUniform:
        return Eigen::VectorXd::Constant(start.size(), (goal - start).norm());
      case Amplitude::kNone:
        break;
    }
    return Eigen::VectorXd::Ones(start.size());
  }

  // Configuration.
  int n_basis_;
  double alpha_z_, beta_z_, alpha_x_;
  Amplitude amplitude_;
  bool demo_velocity_;
  Integrator integrator_;
  int substeps_;
  double width_scale_;
  Eigen::ArrayXd centres_, widths_;
  // Learnt from the demonstration.
  double t0_ = 0, tau_ = 1, dt_ = 0, extent_ = 0;
  Eigen::VectorXd y0_, goal_, z0_, amplitude_value_;
  std::vector<bool> guarded_;
  Eigen::MatrixXd weights_;    ///< N x D
  Eigen::ArrayXXd own_shape_;  ///< forcing_shape(tau_, dt_) (empty if that rollout is too long)
};

inklearn::Plugin* create(const inklearn::Params& params) { return new Dmp(params); }

const inklearn::PluginDescriptor kDescriptor{
    inklearn::kAbiVersion,
    inklearn::PluginKind::kMovementPrimitive,
    "dmp",
    "1.0.0",
    "Discrete dynamical movement primitive (Ijspeert et al. 2013): LWR forcing term, new start, goal and duration",
    INKLEARN_BUILD_ID,
    kParams,
    std::size(kParams),
    &create,
};

}  // namespace

INKLEARN_PLUGIN(kDescriptor)
