// Tests of the "dmp" plugin through the real plugin boundary (PluginRegistry). The synthetic
// forcing test integrates a DMP with known weights here, independently of the plugin (fine-step
// RK4), and checks what LWR recovers from it.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/movement_primitive.hpp"
#include "inklearn/core/loader.hpp"
#include "inklearn/simd/exp.hpp"
#include "inklearn/test/plugins.hpp"

using inklearn::RolloutSpec;
using inklearn::Trajectory;

namespace {

std::shared_ptr<inklearn::MovementPrimitive> make_dmp(const nlohmann::json& params = nlohmann::json::object()) {
  inklearn::PluginRegistry registry;
  registry.load_file(inklearn::test::plugin_file("dmp"));
  return registry.create_as<inklearn::MovementPrimitive>("dmp", params);
}

/// A demonstration sampled at n uniform times over [0, duration] from a curve of time.
Trajectory sample(int n, double duration, const std::function<Eigen::Vector2d(double)>& curve) {
  Trajectory demo;
  demo.time = Eigen::VectorXd::LinSpaced(n, 0.0, duration);
  demo.position.resize(n, 2);
  for (int i = 0; i < n; ++i) demo.position.row(i) = curve(demo.time[i]).transpose();
  return demo;
}

/// Minimum-jerk time law on [0, 1]: starts and ends at rest.
double min_jerk(double u) { return u * u * u * (10.0 - 15.0 * u + 6.0 * u * u); }

double extent(const Trajectory& t) {
  return (t.position.colwise().maxCoeff() - t.position.colwise().minCoeff()).maxCoeff();
}

double max_error(const Trajectory& a, const Trajectory& b) {
  REQUIRE(a.steps() == b.steps());
  return (a.position - b.position).rowwise().norm().maxCoeff();
}

// A smooth open curve (a C-like arc with drift) traversed with minimum-jerk timing.
Trajectory arc_demo() {
  return sample(1000, 2.0, [](double t) {
    const double s = min_jerk(t / 2.0), a = 1.2 * M_PI * s + 0.3;
    return Eigen::Vector2d(10.0 * std::cos(a), 8.0 * std::sin(a) + 3.0 * s);
  });
}

Eigen::VectorXd json_vector(const nlohmann::json& j) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) v[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  return v;
}

}  // namespace

TEST_CASE("LWR recovers a synthetic forcing term") {
  // Known DMP: per-dimension amplitude, N = 30, default gains, smooth known weights.
  const int n_basis = 30;
  const double az = 25.0, bz = az / 4.0, ax = az / 3.0, tau = 2.0;
  const Eigen::ArrayXd c = (-ax * Eigen::ArrayXd::LinSpaced(n_basis, 0.0, 1.0)).exp();
  Eigen::ArrayXd h(n_basis);
  h.head(n_basis - 1) = 1.0 / (c.tail(n_basis - 1) - c.head(n_basis - 1)).square();
  h[n_basis - 1] = h[n_basis - 2];
  const Eigen::ArrayXd idx = Eigen::ArrayXd::LinSpaced(n_basis, 0.0, 1.0);
  Eigen::ArrayXXd w(n_basis, 2);
  w.col(0) = 30.0 + 10.0 * (M_PI * idx).cos();
  w.col(1) = -20.0 + 15.0 * idx.square();
  const Eigen::Vector2d y0(0.0, 1.0), g(3.0, -2.0);
  const auto phi = [&](double x, int j) {
    const Eigen::ArrayXd psi = (-h * (x - c).square()).exp();
    return (psi * w.col(j)).sum() / psi.sum();
  };
  const auto forcing = [&](double x, int j) { return phi(x, j) * x * (g[j] - y0[j]); };

  // Integrate it finely (RK4, 20 substeps per sample), starting at rest.
  const int n = 2001, sub = 20;
  Trajectory demo;
  demo.time = Eigen::VectorXd::LinSpaced(n, 0.0, tau);
  demo.position.resize(n, 2);
  const double dt = tau / (n - 1) / sub;
  for (int j = 0; j < 2; ++j) {
    double y = y0[j], z = 0.0, t = 0.0;
    const auto rhs = [&](double tt, double yy, double zz, double& dy, double& dz) {
      dy = zz / tau;
      dz = (az * (bz * (g[j] - yy) - zz) + forcing(std::exp(-ax * tt / tau), j)) / tau;
    };
    demo.position(0, j) = y;
    for (int i = 1; i < n; ++i) {
      for (int s = 0; s < sub; ++s) {
        double k1y, k1z, k2y, k2z, k3y, k3z, k4y, k4z;
        rhs(t, y, z, k1y, k1z);
        rhs(t + dt / 2, y + dt / 2 * k1y, z + dt / 2 * k1z, k2y, k2z);
        rhs(t + dt / 2, y + dt / 2 * k2y, z + dt / 2 * k2z, k3y, k3z);
        rhs(t + dt, y + dt * k3y, z + dt * k3z, k4y, k4z);
        y += dt / 6 * (k1y + 2 * k2y + 2 * k3y + k4y);
        z += dt / 6 * (k1z + 2 * k2z + 2 * k3z + k4z);
        t += dt;
      }
      demo.position(i, j) = y;
    }
  }

  const auto dmp = make_dmp({{"n_basis", n_basis}, {"amplitude", "per-dimension"}});
  dmp->learn(demo, {});
  const nlohmann::json p = dmp->parameters();
  CHECK((json_vector(p["centres"]).array() - c).abs().maxCoeff() < 1e-12);
  CHECK((json_vector(p["widths"]).array() - h).abs().maxCoeff() < 1e-9 * h.maxCoeff());

  // The demo ends close to, not exactly at, g (the forcing is still slightly active at t = tau),
  // and the plugin takes its last sample as the goal: the demo's exact forcing target is then
  // f_true + alpha_z beta_z (g - y_T), with amplitude y_T - y0. The normal equations of LWR on it,
  // w_i = sum x psi_i f / (a sum x^2 psi_i), are what the plugin must recover from the samples.
  const Eigen::ArrayXd x = (-ax / tau * demo.time.array()).exp();
  for (int j = 0; j < 2; ++j) {
    const double y_end = demo.position(n - 1, j), a = y_end - y0[j];
    Eigen::ArrayXd f_exact(n);
    for (int t = 0; t < n; ++t) f_exact[t] = forcing(x[t], j) + az * bz * (g[j] - y_end);
    const Eigen::ArrayXd learnt = json_vector(p["weights"][static_cast<std::size_t>(j)]).array();
    Eigen::ArrayXd ideal(n_basis);
    for (int i = 0; i < n_basis; ++i) {
      const Eigen::ArrayXd psi = (-h[i] * (x - c[i]).square()).exp();
      ideal[i] = (x * psi * f_exact).sum() / (a * (x.square() * psi).sum());
    }
    // Within 0.5 % of the weight scale (the finite differences at the two ends are the error).
    CHECK((learnt - ideal).abs().maxCoeff() < 5e-3 * w.col(j).abs().maxCoeff());
    // Where the phase is not tiny (x >= 0.05, the part of the movement the forcing shapes), the
    // learnt forcing term is the true one up to LWR's smoothing.
    double worst = 0.0, top = 0.0;
    for (double xx = 0.05; xx <= 1.0; xx += 1e-3) {
      const Eigen::ArrayXd psi = (-h * (xx - c).square()).exp();
      const double f_learnt = (psi * learnt).sum() / psi.sum() * xx * a;
      worst = std::max(worst, std::abs(f_learnt - forcing(xx, j)));
      top = std::max(top, std::abs(forcing(xx, j)));
    }
    CHECK(worst < 0.01 * top);
  }
}

TEST_CASE("the DMP reproduces a smooth 2-D curve within 1 % of its extent") {
  const Trajectory demo = arc_demo();
  for (const char* integrator : {"euler", "rk4"}) {
    const auto dmp = make_dmp({{"integrator", integrator}});
    dmp->learn(demo, {});
    const Trajectory r = dmp->rollout({});
    INFO(integrator);
    CHECK(r.covariance.empty());
    CHECK((r.time - demo.time).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(max_error(r, demo) < 0.01 * extent(demo));
  }
}

TEST_CASE("the DMP reproduces a minimum-jerk movement within 1 % of its extent") {
  const Trajectory demo = sample(1000, 1.5, [](double t) {
    const double s = min_jerk(t / 1.5);
    return Eigen::Vector2d(2.0 + 10.0 * s, -1.0 + 4.0 * s);
  });
  const auto dmp = make_dmp();
  dmp->learn(demo, {});
  CHECK(max_error(dmp->rollout({}), demo) < 0.01 * extent(demo));
}

TEST_CASE("starting at the demonstration's velocity reproduces a demo that does not start at rest") {
  const Trajectory demo =
      sample(1000, 1.0, [](double t) { return Eigen::Vector2d(5.0 * t, std::sin(2.0 * M_PI * t)); });
  const auto from_demo = make_dmp();
  from_demo->learn(demo, {});
  const double err_demo = max_error(from_demo->rollout({}), demo);
  CHECK(err_demo < 0.01 * extent(demo));
  const auto from_rest = make_dmp({{"initial_velocity", "rest"}});
  from_rest->learn(demo, {});
  CHECK(max_error(from_rest->rollout({}), demo) > 2.0 * err_demo);
  CHECK(json_vector(from_demo->parameters()["z0"]).isApprox(Eigen::Vector2d(5.0, 2.0 * M_PI), 1e-4));
}

TEST_CASE("with a new goal the rollout ends at it") {
  const Trajectory demo = arc_demo();
  const double ext = extent(demo);
  for (const char* amplitude : {"uniform", "per-dimension"}) {
    const auto dmp = make_dmp({{"amplitude", amplitude}});
    dmp->learn(demo, {});
    RolloutSpec spec;
    spec.goal = demo.position.bottomRows<1>().transpose() + Eigen::Vector2d(3.0, -2.0);
    spec.start = demo.position.topRows<1>().transpose() + Eigen::Vector2d(-1.0, 0.5);
    const Trajectory r = dmp->rollout(spec);
    INFO(amplitude);
    CHECK((r.position.row(0).transpose() - spec.start).norm() == 0.0);
    CHECK((r.position.bottomRows<1>().transpose() - spec.goal).norm() < 1e-3 * ext);
  }
}

TEST_CASE("uniform amplitude scales the shape uniformly about the start") {
  const Trajectory demo = arc_demo();
  const auto dmp = make_dmp();
  dmp->learn(demo, {});
  const Eigen::Vector2d y0 = demo.position.row(0).transpose(), g = demo.position.bottomRows<1>().transpose();
  RolloutSpec spec;
  spec.start = y0;
  spec.goal = y0 + 0.5 * (g - y0);  // half-size, same direction: the path is the demo scaled by 0.5
  const Trajectory r = dmp->rollout(spec);
  Trajectory expected = demo;
  expected.position = (0.5 * (demo.position.rowwise() - y0.transpose())).rowwise() + y0.transpose();
  CHECK(max_error(r, expected) < 0.01 * extent(expected));
}

TEST_CASE("time_scale 2 gives twice the duration and the same path") {
  const Trajectory demo = arc_demo();
  const auto dmp = make_dmp();
  dmp->learn(demo, {});
  const Trajectory once = dmp->rollout({});
  RolloutSpec slow;
  slow.time_scale = 2.0;
  const Trajectory twice = dmp->rollout(slow);
  const double duration = demo.time[demo.time.size() - 1] - demo.time[0];
  CHECK(twice.time[twice.time.size() - 1] - twice.time[0] == Approx(2.0 * duration).epsilon(1e-9));
  REQUIRE(twice.steps() == 2 * once.steps() - 1);
  double worst = 0.0;
  for (Eigen::Index k = 0; k < once.steps(); ++k)
    worst = std::max(worst, (twice.position.row(2 * k) - once.position.row(k)).norm());
  CHECK(worst < 1e-3 * extent(demo));
}

TEST_CASE("a dimension with start == goal is guarded instead of producing NaN") {
  // An arch: v starts and ends at 0.
  const Trajectory arch = sample(800, 1.0, [](double t) {
    const double s = min_jerk(t);
    return Eigen::Vector2d(10.0 * s, 5.0 * std::sin(M_PI * s));
  });
  const auto per_dim = make_dmp({{"amplitude", "per-dimension"}});
  per_dim->learn(arch, {});
  const Trajectory r = per_dim->rollout({});
  CHECK(r.position.allFinite());
  CHECK(max_error(r, arch) < 0.01 * extent(arch));
  const nlohmann::json guarded = per_dim->parameters()["amplitude"]["guarded"];
  CHECK(guarded == nlohmann::json::array({false, true}));

  // A closed loop: start == goal in every dimension, so the uniform amplitude is guarded too.
  const Trajectory loop = sample(800, 1.0, [](double t) {
    const double a = 2.0 * M_PI * min_jerk(t);
    return Eigen::Vector2d(3.0 * (std::cos(a) - 1.0), 2.0 * std::sin(a));
  });
  const auto uniform = make_dmp({{"n_basis", 150}});  // a full turn needs more bases than 80
  uniform->learn(loop, {});
  const Trajectory rl = uniform->rollout({});
  CHECK(rl.position.allFinite());
  CHECK(max_error(rl, loop) < 0.01 * extent(loop));
  CHECK(uniform->parameters()["amplitude"]["guarded"] == nlohmann::json::array({true, true}));
}

TEST_CASE("many more basis functions than samples still give finite weights and rollouts") {
  const Trajectory demo = sample(5, 1.0, [](double t) { return Eigen::Vector2d(t, t * t); });
  const auto dmp = make_dmp({{"n_basis", 500}});
  dmp->learn(demo, {});
  CHECK(json_vector(dmp->parameters()["weights"][1]).allFinite());
  const Trajectory r = dmp->rollout({});
  CHECK(r.position.allFinite());
  CHECK(r.steps() == 5);
}

TEST_CASE("a demonstration of a few steps rolls out stably: the integration steps are raised where needed") {
  // 3 to 12 steps over a quarter arc: with 2 substeps, alpha_z h / tau reached 6.25 (the damping
  // term alone overshoots and the rollout grew without bound); the rollout now takes at least
  // alpha_z dt / tau steps per output step and stays within the demo's reach. (With 3 points the
  // learnt forcing is crude and the end lags the goal; from 12 points on it reaches it.)
  for (const int n : {3, 4, 6, 12}) {
    const Trajectory demo = sample(n, 1.0, [](double t) { return Eigen::Vector2d(std::cos(t), std::sin(t)); });
    for (const char* integrator : {"euler", "rk4"}) {
      const auto dmp = make_dmp({{"integrator", integrator}, {"substeps", 2}});
      dmp->learn(demo, {});
      const Trajectory r = dmp->rollout({});
      INFO(n << " steps, " << integrator);
      REQUIRE(r.steps() == n);
      CHECK(r.position.allFinite());
      CHECK(r.position.cwiseAbs().maxCoeff() < 3.0);
      if (n >= 12) CHECK((r.position.bottomRows<1>() - demo.position.bottomRows<1>()).norm() < 0.05);
    }
  }
  // A rollout far faster than its output step needs more than the 1e7 steps allowed: a clear error.
  const auto dmp = make_dmp();
  dmp->learn(arc_demo(), {});
  RolloutSpec fast;
  fast.time_scale = 1e-9;
  CHECK_THROWS_WITH(dmp->rollout(fast), Catch::Matchers::Contains("needs more than 1e7 integration steps") &&
                                            Catch::Matchers::Contains("time scale 1e-09"));
}

TEST_CASE("rollout and parameters before learn, and a start of the wrong size, are clear errors") {
  using Catch::Matchers::Contains;
  const auto dmp = make_dmp();
  CHECK_THROWS_MATCHES(dmp->rollout({}), inklearn::AlgorithmError,
                       Catch::Matchers::Message("plugin 'dmp@1.0.0' rollout: called before learn()"));
  CHECK_THROWS_AS(dmp->parameters(), inklearn::AlgorithmError);
  CHECK_THROWS_WITH(dmp->parameters(), Contains("called before learn()"));
  dmp->learn(arc_demo(), {});
  RolloutSpec spec;
  spec.start = Eigen::Vector3d(0, 0, 0);
  CHECK_THROWS_AS(dmp->rollout(spec), inklearn::ConfigError);
  CHECK_THROWS_WITH(dmp->rollout(spec),
                    Contains("start has 3 and goal 2 values, but the demonstration has 2 dimensions"));
}

TEST_CASE("parameters report the gains, the demo's start, goal and duration") {
  const Trajectory demo = arc_demo();
  const auto dmp = make_dmp({{"n_basis", 50}, {"alpha_z", 30.0}});
  dmp->learn(demo, {});
  const nlohmann::json p = dmp->parameters();
  CHECK(p["gains"]["alpha_z"] == 30.0);
  CHECK(p["gains"]["beta_z"] == 7.5);
  CHECK(p["gains"]["alpha_x"] == Approx(10.0));
  CHECK(p["tau"] == Approx(2.0));
  CHECK(p["weights"].size() == 2);
  CHECK(p["weights"][0].size() == 50);
  CHECK(json_vector(p["y0"]).isApprox(demo.position.row(0).transpose()));
  CHECK(json_vector(p["g"]).isApprox(demo.position.bottomRows<1>().transpose()));
}

TEST_CASE("the activations' exp and std::exp agree at the activation floor e^-500") {
  // The plugin fills activations at the floor with std::exp(-500) instead of evaluating them
  // (with simd::exp_nonpositive); that is only the same as evaluating them if both exponentials
  // give this value.
  CHECK(inklearn::simd::exp_nonpositive(-500.0) == std::exp(-500.0));
}

TEST_CASE("weights and rollout equal the method's formulas evaluated with every activation") {
  // A quadratic demo: its three-point derivatives are exact, so the forcing target is known here.
  // The plugin evaluates each basis only where it is above the floor e^-500; this evaluates every
  // activation, psi = exp(max(-h (x - c)^2, -500)), and checks that the weights and the Euler
  // rollout are the same up to rounding, for wide bases and for narrow ones (mostly at the floor).
  const double tau = 2.0, az = 25.0, bz = az / 4.0, ax = az / 3.0;
  const Eigen::Vector2d y0(1.0, -1.0), b(2.0, 0.5), c2(3.0, -2.0);  // y = y0 + b t + c2 t^2
  const int n = 801, n_basis = 150, substeps = 2;
  const Trajectory demo = sample(n, tau, [&](double t) { return Eigen::Vector2d(y0 + b * t + c2 * t * t); });
  const Eigen::Vector2d g = demo.position.row(n - 1).transpose();
  const double amp = (g - y0).norm();  // "uniform" amplitude
  for (const double width_scale : {1.0, 300.0}) {
    CAPTURE(width_scale);
    const auto dmp = make_dmp({{"n_basis", n_basis}, {"width_scale", width_scale}, {"substeps", substeps}});
    dmp->learn(demo, {});
    const nlohmann::json p = dmp->parameters();
    const Eigen::ArrayXd centres = json_vector(p["centres"]).array(), widths = json_vector(p["widths"]).array();
    const auto psi_at = [&](double x) { return (-widths * (x - centres).square()).max(-500.0).exp().eval(); };
    const Eigen::ArrayXd x = (-ax / tau * demo.time.array()).exp();
    Eigen::ArrayXXd w(n_basis, 2);
    for (int j = 0; j < 2; ++j) {
      Eigen::ArrayXd num = Eigen::ArrayXd::Zero(n_basis), den = Eigen::ArrayXd::Zero(n_basis);
      for (int t = 0; t < n; ++t) {
        const double tt = demo.time[t], y = demo.position(t, j), vel = b[j] + 2.0 * c2[j] * tt, acc = 2.0 * c2[j];
        const double f = tau * tau * acc - az * (bz * (g[j] - y) - tau * vel);
        const Eigen::ArrayXd psi = psi_at(x[t]);
        num += psi * x[t] * f;
        den += psi * x[t] * x[t];
      }
      w.col(j) = num / den / amp;
      const Eigen::ArrayXd learnt = json_vector(p["weights"][static_cast<std::size_t>(j)]).array();
      CHECK((learnt - w.col(j)).abs().maxCoeff() <= 1e-9 * w.col(j).abs().maxCoeff());
    }
    // The semi-implicit Euler rollout at the demo's timing with these weights.
    const Trajectory r = dmp->rollout({});
    REQUIRE(r.steps() == n);
    const double h = tau / (n - 1) / substeps;
    double worst = 0.0;
    for (int j = 0; j < 2; ++j) {
      double y = y0[j], z = tau * b[j];  // z(0) = tau y'(0)
      for (int s = 0; s < (n - 1) * substeps; ++s) {
        const double xs = std::exp(-ax / tau * (s * h));
        const Eigen::ArrayXd psi = psi_at(xs);
        const double f = (psi * w.col(j)).sum() / psi.sum() * xs * amp;
        z += h * (az * (bz * (g[j] - y) - z) + f) / tau;
        y += h * z / tau;
        if ((s + 1) % substeps == 0) worst = std::max(worst, std::abs(y - r.position((s + 1) / substeps, j)));
      }
    }
    CHECK(worst <= 1e-9 * extent(demo));
  }
}
