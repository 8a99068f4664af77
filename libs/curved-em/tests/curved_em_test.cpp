// Unit tests of the curved-axis EM engine's pieces (inklearn/curved_em/curved_em.hpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/LU>

#include "detail.hpp"  // the engine internals (src/, on this test's include path)
#include "inklearn/core/errors.hpp"
#include "inklearn/core/rng.hpp"
#include "inklearn/curved_em/curved_em.hpp"

namespace curved = inklearn::curved;
using inklearn::AxisType;
using inklearn::Component;

namespace {

Eigen::Matrix2d rotation(double angle) {
  Eigen::Matrix2d Q;
  Q << std::cos(angle), std::sin(angle), -std::sin(angle), std::cos(angle);
  return Q;
}

// Samples of a curved component: arc position s ~ N(0, s1), normal offset d ~ N(0, s2) about the
// parabola y2 = c y1^2 + b in the frame (T, Q).
Eigen::MatrixXd curved_samples(int n, double c, double b, const Eigen::Matrix2d& Q, const Eigen::Vector2d& T, double s1,
                               double s2, std::uint64_t seed) {
  inklearn::Rng rng(seed);
  Eigen::MatrixXd X(n, 2);
  for (int i = 0; i < n; ++i) {
    const double z = inklearn::curve::abscissa_at_arc_length(c, std::sqrt(s1) * rng.normal());
    const Eigen::Vector2d normal = Eigen::Vector2d(-2.0 * c * z, 1.0).normalized();
    const Eigen::Vector2d y = Eigen::Vector2d(z, c * z * z + b) + std::sqrt(s2) * rng.normal() * normal;
    X.row(i) = (Q.transpose() * y + T).transpose();
  }
  return X;
}

// The figures' example data (docs/curved-mixtures.md): a quarter circle of radius 20 px and an S
// curve, 1200 points with ~0.6 px noise, as x,y rows after a header line.
Eigen::MatrixXd arc_and_s_curve() {
  std::ifstream in(std::string(INKLEARN_CURVED_EM_TEST_DATA) + "/arc_s_curve.csv");
  REQUIRE(in);
  std::string line;
  std::getline(in, line);
  std::vector<double> v;
  while (std::getline(in, line)) {
    const std::size_t comma = line.find(',');
    v.push_back(std::stod(line.substr(0, comma)));
    v.push_back(std::stod(line.substr(comma + 1)));
  }
  REQUIRE(v.size() == 2400);
  return Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>>(v.data(), 1200, 2);
}

// Largest fall of a trace between consecutive iterations, relative to the earlier value (0: none).
double largest_relative_drop(const std::vector<double>& trace) {
  double drop = 0.0;
  for (std::size_t i = 1; i < trace.size(); ++i)
    drop = std::max(drop, (trace[i - 1] - trace[i]) / std::abs(trace[i - 1]));
  return drop;
}

}  // namespace

TEST_CASE("principal_frame: major row first, det +1, dominant coordinate positive, tracks the previous sign") {
  const Eigen::Vector2d along = Eigen::Vector2d(-1.0, -0.3).normalized();  // major direction, pointing left
  Eigen::Matrix2d C = 9.0 * along * along.transpose() +
                      1.0 * Eigen::Vector2d(-along[1], along[0]) * Eigen::Vector2d(-along[1], along[0]).transpose();
  const curved::Frame f = curved::principal_frame(C);
  CHECK(f.lambda_major == Approx(9.0));
  CHECK(f.lambda_minor == Approx(1.0));
  CHECK(f.rotation.determinant() == Approx(1.0));
  CHECK(f.rotation(0, 0) > 0.0);  // flipped to point left-to-right
  CHECK(std::abs(f.rotation.row(0).dot(along)) == Approx(1.0));
  CHECK((f.rotation * C * f.rotation.transpose()).isApprox(Eigen::Vector2d(9, 1).asDiagonal().toDenseMatrix(), 1e-12));

  // Mostly vertical: the v coordinate is made positive (top to bottom).
  const Eigen::Vector2d down = Eigen::Vector2d(0.2, -1.0).normalized();
  const curved::Frame g = curved::principal_frame(4.0 * down * down.transpose() + 0.5 * Eigen::Matrix2d::Identity());
  CHECK(g.rotation(0, 1) > 0.0);

  // With a previous direction, the sign follows it instead.
  const Eigen::Vector2d previous(-1.0, 0.0);
  const curved::Frame h = curved::principal_frame(C, &previous);
  CHECK(h.rotation.row(0).dot(previous) > 0.0);
  CHECK(h.rotation.determinant() == Approx(1.0));
}

TEST_CASE("fit_parabola is exact on exact data and gives c = 0 when all y1 are equal to 0") {
  Eigen::VectorXd y1 = Eigen::VectorXd::LinSpaced(41, -20, 20);
  Eigen::VectorXd y2 = 0.03 * y1.array().square() - 2.0;
  Eigen::VectorXd w = Eigen::VectorXd::Ones(41);
  w[3] = 5.0;
  const curved::Parabola p = curved::fit_parabola(y1, y2, w);
  CHECK(p.c == Approx(0.03).epsilon(1e-12));
  CHECK(p.b == Approx(-2.0).epsilon(1e-12));

  const Eigen::VectorXd zeros = Eigen::VectorXd::Zero(5);
  Eigen::VectorXd v(5);
  v << 1, 2, 3, 4, 5;
  const curved::Parabola q = curved::fit_parabola(zeros, v, Eigen::VectorXd::Ones(5));
  CHECK(q.c == Approx(0.0).margin(1e-12));
  CHECK(q.b == Approx(3.0));
}

TEST_CASE("second moments are the weighted mean squares of the arc positions and normal offsets") {
  // Points at known arc length s and normal offset d (inside the radius of curvature: one root).
  const double c = 0.02, b = 1.5;
  Component axis;
  axis.type = AxisType::kCurved;
  axis.translation = Eigen::Vector2d(10, -4);
  axis.rotation = rotation(0.7);
  axis.curvature = c;
  axis.offset = b;
  const double s[] = {-12, -5, -1, 0, 2, 7, 15};
  const double d[] = {1.0, -2.0, 0.5, 1.5, -0.7, 2.5, -1.2};
  const double wv[] = {1, 2, 1, 3, 1, 0.5, 1};
  Eigen::MatrixXd X(7, 2);
  Eigen::VectorXd w(7);
  double e1 = 0, e2 = 0, total = 0;
  for (int i = 0; i < 7; ++i) {
    const double z = inklearn::curve::abscissa_at_arc_length(c, s[i]);
    const Eigen::Vector2d normal = Eigen::Vector2d(-2.0 * c * z, 1.0).normalized();
    const Eigen::Vector2d y = Eigen::Vector2d(z, c * z * z + b) + d[i] * normal;
    X.row(i) = (axis.rotation.transpose() * y + axis.translation).transpose();
    w[i] = wv[i];
    e1 += wv[i] * s[i] * s[i];
    e2 += wv[i] * d[i] * d[i];
    total += wv[i];
  }
  const curved::AxisVariances v = curved::axis_second_moments(
      X, w, axis, 50.0, 2.0, inklearn::curve::ProjectionRule::kMinima, curved::RootWeights::kJoint, 1e-6);
  CHECK(v.sigma1 == Approx(e1 / total).epsilon(1e-9));
  CHECK(v.sigma2 == Approx(e2 / total).epsilon(1e-9));
  // The floor applies.
  const curved::AxisVariances f = curved::axis_second_moments(
      X, w, axis, 50.0, 2.0, inklearn::curve::ProjectionRule::kMinima, curved::RootWeights::kJoint, 1e3);
  CHECK(f.sigma2 == 1e3);
}

TEST_CASE("c -> 0: the curved M-step moments tend to the weighted PCA eigenvalues") {
  const Eigen::MatrixXd X = curved_samples(2000, 0.0, 0.0, rotation(0.3), Eigen::Vector2d(5, 5), 40.0, 2.0, 7);
  const Eigen::VectorXd w = Eigen::VectorXd::Ones(X.rows());
  const curved::WeightedMoments m = curved::weighted_moments(X, w);
  const curved::Frame f = curved::principal_frame(m.covariance);
  Component axis;
  axis.translation = m.mean;
  axis.rotation = f.rotation;
  for (const double c : {1e-4, 1e-6, 1e-9}) {
    axis.curvature = c;
    const curved::AxisVariances v =
        curved::axis_second_moments(X, w, axis, f.lambda_major, f.lambda_minor,
                                    inklearn::curve::ProjectionRule::kMinima, curved::RootWeights::kJoint, 1e-9);
    const double tol = 1e-4 + c * 1e3;
    CHECK(v.sigma1 == Approx(f.lambda_major).epsilon(tol));
    CHECK(v.sigma2 == Approx(f.lambda_minor).epsilon(tol));
  }
  // And the completed curved component with c = 0 has the PCA covariance.
  axis.curvature = 0.0;
  axis.sigma1 = f.lambda_major;
  axis.sigma2 = f.lambda_minor;
  curved::complete_curved(axis);
  CHECK(axis.covariance.isApprox(m.covariance, 1e-9));
  CHECK(axis.mean.isApprox(m.mean, 1e-12));
}

TEST_CASE("fit recovers a single curved component and its log-likelihood matches Mixture's") {
  const Eigen::Matrix2d Q = rotation(-0.4);
  const Eigen::Vector2d T(60, 40);
  const Eigen::MatrixXd X = curved_samples(3000, 0.015, 0.0, Q, T, 400.0, 1.0, 11);
  curved::Options o;
  o.components = 1;
  const curved::Result r = curved::fit(X, o);
  REQUIRE(r.mixture.size() == 1);
  const Component& k = r.mixture[0];
  CHECK(k.type == AxisType::kCurved);
  // The frame may come out flipped (c -> -c with row 2); |c| is the recovered curvature.
  CHECK(std::abs(k.curvature) == Approx(0.015).epsilon(0.05));
  CHECK(r.log_likelihood == Approx(r.mixture.log_likelihood(X)).epsilon(1e-12));
  CHECK(curved::log_likelihood(r.mixture, X, inklearn::curve::ProjectionRule::kMinima) ==
        Approx(r.log_likelihood).epsilon(1e-12));
  const inklearn::AxisCoordinates a = r.mixture.axis_coordinates(X);
  CHECK((a.l1 - r.axes.l1).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((a.l2 - r.axes.l2).cwiseAbs().maxCoeff() < 1e-9);
  CHECK(r.details()["curved_components"] == 1);
}

TEST_CASE("pruned E-step: several components, same log-likelihood as the unpruned Mixture") {
  Eigen::MatrixXd X(4000, 2);
  X << curved_samples(2000, 0.02, 0.0, rotation(0.2), Eigen::Vector2d(0, 0), 300.0, 1.5, 3),
      curved_samples(2000, -0.01, 0.0, rotation(1.4), Eigen::Vector2d(40, 10), 500.0, 2.0, 4);
  curved::Options o;
  o.components = 4;
  o.seed = 5;
  const curved::Result r = curved::fit(X, o);
  CHECK(r.log_likelihood == Approx(r.mixture.log_likelihood(X)).epsilon(1e-9));
  const curved::Result again = curved::fit(X, o);
  CHECK(again.log_likelihood == r.log_likelihood);
  CHECK(again.trace == r.trace);
  // The trace never ends below its best (best-likelihood tracking).
  CHECK(r.log_likelihood == *std::max_element(r.trace.begin(), r.trace.end()));
}

TEST_CASE("fit rejects bad input with DataError / ConfigError") {
  curved::Options o;
  CHECK_THROWS_AS(curved::fit(Eigen::MatrixXd::Zero(10, 3), o), inklearn::DataError);
  CHECK_THROWS_AS(curved::fit(Eigen::MatrixXd::Zero(0, 2), o), inklearn::DataError);
  o.components = 5;
  CHECK_THROWS_WITH(curved::fit(Eigen::MatrixXd::Random(3, 2), o), Catch::Matchers::Contains("exceed"));
  Eigen::MatrixXd bad = Eigen::MatrixXd::Random(10, 2);
  bad(4, 1) = std::nan("");
  o.components = 1;
  CHECK_THROWS_AS(curved::fit(bad, o), inklearn::DataError);
  // Coordinates whose squares overflow (here 1e300, 1e160) are refused up front, naming the
  // sample and the bound; 1e60 itself still fits (every init: k-means restarts, chunks, FCM).
  Eigen::MatrixXd line(40, 2);
  for (Eigen::Index n = 0; n < line.rows(); ++n)
    line.row(n) << static_cast<double>(n), 0.1 * static_cast<double>(n * n % 7);
  for (const double scale : {1e300, 1e160}) {
    const Eigen::MatrixXd huge = line * (scale / 39.0);
    CHECK_THROWS_WITH(curved::fit(huge, o), Catch::Matchers::Contains("sample 39") &&
                                                Catch::Matchers::Contains("coordinates must lie within"));
  }
  o.components = 2;
  for (const curved::Init init : {curved::Init::kKMeansPlusPlus, curved::Init::kChunks, curved::Init::kFcm}) {
    o.init = init;
    const curved::Result r = curved::fit(line * (1e60 / 39.0), o);
    CHECK(r.mixture.size() == 2);
    CHECK(std::isfinite(r.log_likelihood));
  }
}

TEST_CASE("parameter tables resolve with defaults and map to Options") {
  const auto table = curved::join_params(curved::kEmParams, curved::kFuzzyParams);
  const inklearn::ParamTable t{table.data(), table.size()};
  const inklearn::Params p = inklearn::Params::resolve(t, {{"components", 3}, {"projection", "nearest"}, {"seed", 0}});
  const curved::Options o = curved::options_from_params(p, true, 42);
  CHECK(o.components == 3);
  CHECK(o.seed == 42);
  CHECK(o.projection == inklearn::curve::ProjectionRule::kNearest);
  CHECK(o.fuzzy.enabled);
  CHECK(o.sigma_min2 == 0.25);
  CHECK(o.kappa_min == 0.05);
  CHECK_FALSE(o.m_step_guard);
  const inklearn::Params on = inklearn::Params::resolve(t, {{"components", 3}, {"m_step_guard", "on"}});
  CHECK(curved::options_from_params(on, false, 1).m_step_guard);
  const inklearn::Params bad = inklearn::Params::resolve(t, {{"components_min", 5}, {"components_max", 2}});
  CHECK_THROWS_AS(curved::options_from_params(bad, true, 1), inklearn::ConfigError);
}

TEST_CASE("every engine option gives a valid mixture on two curved strokes") {
  Eigen::MatrixXd X(1200, 2);
  X << curved_samples(600, 0.02, 0.0, rotation(0.2), Eigen::Vector2d(0, 0), 300.0, 1.5, 13),
      curved_samples(600, -0.015, 0.0, rotation(1.3), Eigen::Vector2d(30, 20), 400.0, 2.0, 14);
  std::vector<std::pair<const char*, curved::Options>> cases;
  auto add = [&](const char* name, auto&& set) {
    curved::Options o;
    o.components = 4;
    o.max_iter = 60;
    set(o);
    cases.emplace_back(name, o);
  };
  add("chunks", [](curved::Options& o) { o.init = curved::Init::kChunks; });
  add("fcm", [](curved::Options& o) { o.init = curved::Init::kFcm; });
  add("all_roots", [](curved::Options& o) { o.projection = inklearn::curve::ProjectionRule::kAllRoots; });
  add("nearest", [](curved::Options& o) { o.projection = inklearn::curve::ProjectionRule::kNearest; });
  add("hard", [](curved::Options& o) { o.lsfm_assignment = curved::LsfmAssignment::kHard; });
  add("per_coordinate", [](curved::Options& o) { o.root_weights = curved::RootWeights::kPerCoordinate; });
  add("absolute", [](curved::Options& o) { o.curvature_test = curved::CurvatureTest::kAbsolute; });
  add("drop", [](curved::Options& o) {
    o.empty_policy = curved::EmptyPolicy::kDrop;
    o.components = 12;
  });
  add("linear only", [](curved::Options& o) { o.curved = false; });
  add("fuzzy neg_log", [](curved::Options& o) {
    o.fuzzy.enabled = true;
    o.fuzzy.dissimilarity = curved::Dissimilarity::kNegLog;
  });
  add("fuzzy distance fixed", [](curved::Options& o) {
    o.fuzzy.enabled = true;
    o.fuzzy.dissimilarity = curved::Dissimilarity::kDistance;
    o.fuzzy.schedule = curved::FuzzySchedule::kFixed;
    o.fuzzy.exponent = curved::FuzzyExponent::kDoubleInverse;
    o.fuzzy.mixing = curved::FuzzyMixing::kPlain;
  });
  add("fuzzy only", [](curved::Options& o) {
    o.fuzzy.enabled = true;
    o.fuzzy.schedule = curved::FuzzySchedule::kOnly;
  });
  for (const auto& [name, o] : cases) {
    INFO(name);
    const curved::Result r = curved::fit(X, o);
    CHECK_NOTHROW(r.mixture.validate());
    CHECK(std::isfinite(r.log_likelihood));
    CHECK(r.iterations <= o.max_iter);
    CHECK(r.axes.l2.size() == X.rows());
    if (!o.curved) CHECK(r.curved_components() == 0);
    if (o.fuzzy.enabled) CHECK(r.fuzzy_iterations >= 1);
    if (o.empty_policy == curved::EmptyPolicy::kDrop) CHECK(r.mixture.size() <= o.components);
  }
}

TEST_CASE("m_step_guard: the EM trace on the arc + S curve no longer falls and ends higher") {
  const Eigen::MatrixXd X = arc_and_s_curve();
  curved::Options o;
  o.components = 4;
  const curved::Result off = curved::fit(X, o);
  // Without the guard the first M-step turns the frames of the bent components and the logL falls
  // by ~0.23 nats per sample; EM never recovers and returns its start.
  REQUIRE(off.trace.size() >= 2);
  CHECK(off.trace[1] < off.trace[0] - 0.1 * 1200);
  CHECK(off.log_likelihood == off.trace[0]);
  CHECK_FALSE(off.details().contains("guard_kept"));
  o.m_step_guard = true;
  const curved::Result on = curved::fit(X, o);
  // Every component's weighted log-density is non-decreasing in each M-step (the mixing weights
  // and LINEAR steps are exact maximisers), so by the EM bound the logL is too, up to round-off
  // and the e^-20 posterior pruning.
  CHECK(largest_relative_drop(on.trace) < 1e-9);
  CHECK(on.trace[1] > on.trace[0]);
  CHECK(on.log_likelihood > off.log_likelihood + 0.02 * 1200);
  CHECK(on.log_likelihood == Approx(on.mixture.log_likelihood(X)).epsilon(1e-9));
  REQUIRE(on.guard_kept.has_value());
  CHECK(*on.guard_kept > 0);
  CHECK(on.details()["guard_kept"] == *on.guard_kept);
  CHECK_NOTHROW(on.mixture.validate());
}

TEST_CASE("m_step_guard in the fuzzy phase: fgmm on the arc + S curve ends no lower") {
  const Eigen::MatrixXd X = arc_and_s_curve();
  for (const int k : {3, 4, 6}) {
    INFO("K = " << k);
    curved::Options o;
    o.components = k;
    o.fuzzy.enabled = true;
    const curved::Result off = curved::fit(X, o);
    o.m_step_guard = true;
    const curved::Result on = curved::fit(X, o);
    CHECK(on.log_likelihood >= off.log_likelihood);
    CHECK(on.fuzzy_iterations >= 1);
    CHECK(*on.guard_kept > 0);
  }
}

TEST_CASE("project_batch gives the bits of project_roots_from, point by point") {
  // Curves of both signs and c = 0, points near and far (monotone cubics, and k <= 0 where
  // curve::project takes over), warm starts near the foot, far off and missing (NaN).
  inklearn::Rng rng(11);
  std::size_t compared = 0, batched = 0;
  for (const double c : {0.0, 1e-5, -0.003, 0.02, -0.4, 2.5})
    for (const double b : {0.0, -3.0, 7.5}) {
      std::vector<double> y1, y2, hint;
      for (int j = 0; j < 300; ++j) {
        const double u = (rng.uniform() - 0.5) * 120.0;
        y1.push_back(u);
        y2.push_back(c * u * u + b + (rng.uniform() - 0.5) * (j % 3 == 0 ? 400.0 : 8.0));
        hint.push_back(j % 5 == 0   ? std::numeric_limits<double>::quiet_NaN()
                       : j % 5 == 1 ? u + 1e3
                                    : u + (rng.uniform() - 0.5) * 2.0);
      }
      for (const auto rule : {inklearn::curve::ProjectionRule::kNearest, inklearn::curve::ProjectionRule::kAllRoots}) {
        std::vector<inklearn::curved::RootSet> out(y1.size());
        inklearn::curved::detail::BatchScratch scratch;
        inklearn::curved::detail::project_batch(c, b, y1.data(), y2.data(), hint.data(), y1.size(), rule, out.data(),
                                                scratch);
        batched += scratch.at.size();
        for (std::size_t j = 0; j < y1.size(); ++j) {
          const auto one = inklearn::curved::detail::project_roots_from(c, b, y1[j], y2[j], rule, hint[j]);
          REQUIRE(out[j].count == one.count);
          for (int r = 0; r < one.count; ++r) {
            const auto v = static_cast<std::size_t>(r);
            REQUIRE(std::bit_cast<std::uint64_t>(out[j].z[v]) == std::bit_cast<std::uint64_t>(one.z[v]));
            REQUIRE(std::bit_cast<std::uint64_t>(out[j].l1[v]) == std::bit_cast<std::uint64_t>(one.l1[v]));
            REQUIRE(std::bit_cast<std::uint64_t>(out[j].l2[v]) == std::bit_cast<std::uint64_t>(one.l2[v]));
          }
          ++compared;
        }
      }
    }
  CHECK(compared == 6 * 3 * 2 * 300);
  CHECK(batched > compared / 3);              // the batch path is exercised
  CHECK(batched < compared - compared / 10);  // and curve::project's (c = 0, k <= 0) too
}
