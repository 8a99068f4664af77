#include "inklearn/core/mixture.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "inklearn/core/curve_axis.hpp"
#include "inklearn/core/errors.hpp"

namespace inklearn {
namespace {

constexpr double kLog2Pi = 1.8378770664093454836;
constexpr double kLogFloor = -700.0;  // method.md §2.3.6: clamp log p >= -700

// log of Eq. 11 for one sample, with the per-root terms (for L1/L2 weighting) when asked.
double curved_log_density(const Component& k, const Eigen::Vector2d& x, double* l1_mean, double* l2_mean) {
  const Eigen::Vector2d y = k.rotation * (x - k.translation);
  const curve::Projection p = curve::project(k.curvature, k.offset, y[0], y[1]);
  double logs[3], l1s[3];
  double top = -std::numeric_limits<double>::infinity();
  for (int j = 0; j < p.count; ++j) {
    l1s[j] = curve::arc_length(k.curvature, p.z[static_cast<std::size_t>(j)]);
    const double l2 = p.distance[static_cast<std::size_t>(j)];
    logs[j] = -0.5 * (l1s[j] * l1s[j] / k.sigma1 + l2 * l2 / k.sigma2);
    top = std::max(top, logs[j]);
  }
  double sum = 0.0;
  for (int j = 0; j < p.count; ++j) sum += std::exp(logs[j] - top);
  if (l1_mean != nullptr) {
    double a = 0.0, d = 0.0;
    for (int j = 0; j < p.count; ++j) {
      const double r = std::exp(logs[j] - top) / sum;
      a += r * l1s[j];
      d += r * p.distance[static_cast<std::size_t>(j)];
    }
    *l1_mean = a;
    *l2_mean = d;
  }
  return top + std::log(sum) - std::log(2.0 * M_PI) - 0.5 * std::log(k.sigma1 * k.sigma2);
}

// Major principal direction of a covariance (unit vector).
Eigen::VectorXd major_axis(const Eigen::MatrixXd& cov) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(cov);
  return es.eigenvectors().col(cov.rows() - 1);
}

Eigen::VectorXd vec_from_json(const nlohmann::json& j, const char* what) {
  if (!j.is_array()) throw DataError(std::string("mixture JSON: '") + what + "' must be an array");
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) v[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  return v;
}

Eigen::MatrixXd mat_from_json(const nlohmann::json& j, const char* what) {
  if (!j.is_array() || j.empty() || !j[0].is_array())
    throw DataError(std::string("mixture JSON: '") + what + "' must be an array of rows");
  Eigen::MatrixXd m(static_cast<Eigen::Index>(j.size()), static_cast<Eigen::Index>(j[0].size()));
  for (std::size_t r = 0; r < j.size(); ++r) {
    if (j[r].size() != j[0].size()) throw DataError(std::string("mixture JSON: ragged matrix '") + what + "'");
    for (std::size_t c = 0; c < j[r].size(); ++c)
      m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = j[r][c].get<double>();
  }
  return m;
}

nlohmann::json mat_to_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

Mixture::Mixture(int dim, std::vector<Component> components) : dim_(dim), components_(std::move(components)) {
  if (dim < 1) throw DataError("mixture: " + std::to_string(dim) + " dimensions; a mixture needs at least 1");
}

Component Mixture::linear_component(double weight, const Eigen::VectorXd& mean, const Eigen::MatrixXd& covariance) {
  Component k;
  k.weight = weight;
  k.type = AxisType::kLinear;
  k.mean = mean;
  k.covariance = covariance;
  const Eigen::Index d = mean.size();
  if (d == 0) throw DataError("mixture component: the mean has 0 values; a component needs at least 1 dimension");
  if (covariance.rows() != d || covariance.cols() != d)
    throw DataError("mixture component: a mean of " + std::to_string(d) + " values needs a " + std::to_string(d) +
                    " x " + std::to_string(d) + " covariance, got " + std::to_string(covariance.rows()) + " x " +
                    std::to_string(covariance.cols()));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(covariance);
  const Eigen::VectorXd& ev = es.eigenvalues();
  k.sigma1 = ev[d - 1];
  k.sigma2 = d >= 2 ? ev[d - 2] : ev[0];
  if (d == 2) {
    Eigen::Vector2d major = es.eigenvectors().col(1);
    k.rotation.row(0) = major.transpose();
    k.rotation.row(1) = Eigen::Vector2d(-major[1], major[0]).transpose();  // det = +1
    k.translation = mean;
  } else if (d > 2) {
    k.translation = mean.head<2>();
  } else {
    k.translation = Eigen::Vector2d(mean[0], 0.0);
  }
  return k;
}

Eigen::MatrixXd Mixture::log_weighted_densities(const Eigen::Ref<const Eigen::MatrixXd>& X) const {
  if (X.cols() != dim_)
    throw DataError("mixture: samples have " + std::to_string(X.cols()) + " columns, the mixture " +
                    std::to_string(dim_));
  const Eigen::Index n = X.rows();
  Eigen::MatrixXd out(n, size());
  for (int k = 0; k < size(); ++k) {
    const Component& c = components_[static_cast<std::size_t>(k)];
    const double logw = c.weight > 0 ? std::log(c.weight) : -std::numeric_limits<double>::infinity();
    if (c.type == AxisType::kCurved) {
      for (Eigen::Index i = 0; i < n; ++i)
        out(i, k) = logw + std::max(kLogFloor, curved_log_density(c, X.row(i).transpose(), nullptr, nullptr));
      continue;
    }
    Eigen::LLT<Eigen::MatrixXd> llt(c.covariance);
    if (llt.info() != Eigen::Success)
      throw AlgorithmError("mixture: covariance of component " + std::to_string(k) + " is not positive definite");
    const Eigen::MatrixXd L = llt.matrixL();
    const double logdet = 2.0 * L.diagonal().array().log().sum();
    Eigen::MatrixXd centred = (X.rowwise() - c.mean.transpose()).transpose();  // D x N
    L.triangularView<Eigen::Lower>().solveInPlace(centred);
    const Eigen::ArrayXd maha = centred.colwise().squaredNorm().transpose().array();
    out.col(k) = (logw - 0.5 * (dim_ * kLog2Pi + logdet + maha)).max(kLogFloor + logw).matrix();
  }
  return out;
}

Eigen::VectorXd Mixture::log_density(const Eigen::Ref<const Eigen::MatrixXd>& X) const {
  const Eigen::MatrixXd lw = log_weighted_densities(X);
  const Eigen::VectorXd top = lw.rowwise().maxCoeff();
  return top.array() + (lw.colwise() - top).array().exp().rowwise().sum().log();
}

double Mixture::log_likelihood(const Eigen::Ref<const Eigen::MatrixXd>& X) const { return log_density(X).sum(); }

Eigen::MatrixXd Mixture::responsibilities(const Eigen::Ref<const Eigen::MatrixXd>& X) const {
  Eigen::MatrixXd lw = log_weighted_densities(X);
  const Eigen::VectorXd top = lw.rowwise().maxCoeff();
  lw = (lw.colwise() - top).array().exp().matrix();
  const Eigen::VectorXd sum = lw.rowwise().sum();
  return lw.array().colwise() / sum.array();
}

int Mixture::free_parameters() const {
  int p = size() - 1;
  for (const auto& c : components_) p += c.type == AxisType::kCurved ? 7 : dim_ + dim_ * (dim_ + 1) / 2;
  return p;
}

double Mixture::bic(const Eigen::Ref<const Eigen::MatrixXd>& X) const {
  return -2.0 * log_likelihood(X) + free_parameters() * std::log(static_cast<double>(X.rows()));
}

AxisCoordinates Mixture::axis_coordinates(const Eigen::Ref<const Eigen::MatrixXd>& X) const {
  const Eigen::MatrixXd lw = log_weighted_densities(X);
  const Eigen::Index n = X.rows();
  AxisCoordinates a;
  a.component.resize(n);
  a.l1.resize(n);
  a.l2.resize(n);
  std::vector<Eigen::VectorXd> axes(components_.size());
  for (std::size_t k = 0; k < components_.size(); ++k)
    if (components_[k].type == AxisType::kLinear && dim_ != 2) axes[k] = major_axis(components_[k].covariance);
  for (Eigen::Index i = 0; i < n; ++i) {
    int k = 0;
    lw.row(i).maxCoeff(&k);
    a.component[i] = k;
    const Component& c = components_[static_cast<std::size_t>(k)];
    if (c.type == AxisType::kCurved) {
      curved_log_density(c, X.row(i).transpose(), &a.l1[i], &a.l2[i]);
    } else if (dim_ == 2) {
      const Eigen::Vector2d y = c.rotation * (X.row(i).transpose() - c.mean);
      a.l1[i] = y[0];
      a.l2[i] = std::abs(y[1]);
    } else {
      const Eigen::VectorXd d = X.row(i).transpose() - c.mean;
      a.l1[i] = axes[static_cast<std::size_t>(k)].dot(d);
      a.l2[i] = (d - a.l1[i] * axes[static_cast<std::size_t>(k)]).norm();
    }
  }
  return a;
}

void Mixture::validate() const {
  if (components_.empty()) throw AlgorithmError("mixture has no components");
  if (dim_ < 1) throw AlgorithmError("mixture has dimension " + std::to_string(dim_));
  double total = 0.0;
  for (std::size_t k = 0; k < components_.size(); ++k) {
    const Component& c = components_[k];
    const std::string name = "component " + std::to_string(k);
    if (!std::isfinite(c.weight) || c.weight < 0.0) throw AlgorithmError(name + ": weight " + std::to_string(c.weight));
    total += c.weight;
    if (c.mean.size() != dim_ || c.covariance.rows() != dim_ || c.covariance.cols() != dim_)
      throw AlgorithmError(name + ": mean/covariance size does not match dimension " + std::to_string(dim_));
    if (!c.mean.allFinite() || !c.covariance.allFinite() || !c.translation.allFinite() || !c.rotation.allFinite() ||
        !std::isfinite(c.curvature) || !std::isfinite(c.offset))
      throw AlgorithmError(name + ": non-finite parameter");
    if (!(c.sigma1 > 0.0) || !(c.sigma2 > 0.0) || !std::isfinite(c.sigma1) || !std::isfinite(c.sigma2))
      throw AlgorithmError(name + ": axis variances must be finite and > 0");
    if ((c.covariance - c.covariance.transpose()).cwiseAbs().maxCoeff() >
        1e-9 * (1.0 + c.covariance.cwiseAbs().maxCoeff()))
      throw AlgorithmError(name + ": covariance is not symmetric");
    if (Eigen::LLT<Eigen::MatrixXd>(c.covariance).info() != Eigen::Success)
      throw AlgorithmError(name + ": covariance is not positive definite");
    if (c.type == AxisType::kCurved && dim_ != 2) throw AlgorithmError(name + ": curved components need D = 2");
  }
  if (std::abs(total - 1.0) > 1e-8) throw AlgorithmError("mixture weights sum to " + std::to_string(total) + ", not 1");
}

nlohmann::json Mixture::to_json() const {
  nlohmann::json comps = nlohmann::json::array();
  for (const auto& c : components_) {
    comps.push_back({{"weight", c.weight},
                     {"type", c.type == AxisType::kCurved ? "curved" : "linear"},
                     {"mean", std::vector<double>(c.mean.data(), c.mean.data() + c.mean.size())},
                     {"covariance", mat_to_json(c.covariance)},
                     {"translation", {c.translation[0], c.translation[1]}},
                     {"rotation", mat_to_json(c.rotation)},
                     {"curvature", c.curvature},
                     {"offset", c.offset},
                     {"sigma1", c.sigma1},
                     {"sigma2", c.sigma2}});
  }
  return {{"format", "inklearn.mixture"}, {"version", 1}, {"dim", dim_}, {"components", comps}};
}

Mixture Mixture::from_json(const nlohmann::json& j) {
  try {
    if (j.value("format", "") != "inklearn.mixture")
      throw DataError("mixture JSON: 'format' must be \"inklearn.mixture\"");
    if (j.value("version", 0) != 1)
      throw DataError("mixture JSON: unsupported version " + j.value("version", nlohmann::json()).dump());
    const int dim = j.at("dim").get<int>();
    std::vector<Component> comps;
    for (const auto& cj : j.at("components")) {
      Component c;
      c.weight = cj.at("weight").get<double>();
      const std::string type = cj.at("type").get<std::string>();
      if (type != "linear" && type != "curved") throw DataError("mixture JSON: unknown component type '" + type + "'");
      c.type = type == "curved" ? AxisType::kCurved : AxisType::kLinear;
      c.mean = vec_from_json(cj.at("mean"), "mean");
      c.covariance = mat_from_json(cj.at("covariance"), "covariance");
      const Eigen::VectorXd t = vec_from_json(cj.at("translation"), "translation");
      if (t.size() != 2) throw DataError("mixture JSON: 'translation' must have 2 entries");
      c.translation = t;
      const Eigen::MatrixXd q = mat_from_json(cj.at("rotation"), "rotation");
      if (q.rows() != 2 || q.cols() != 2) throw DataError("mixture JSON: 'rotation' must be 2 x 2");
      c.rotation = q;
      c.curvature = cj.at("curvature").get<double>();
      c.offset = cj.at("offset").get<double>();
      c.sigma1 = cj.at("sigma1").get<double>();
      c.sigma2 = cj.at("sigma2").get<double>();
      comps.push_back(std::move(c));
    }
    Mixture m(dim, std::move(comps));
    m.validate();
    return m;
  } catch (const nlohmann::json::exception& e) {
    throw DataError(std::string("mixture JSON: ") + e.what());
  } catch (const AlgorithmError& e) {
    throw DataError(std::string("mixture JSON: ") + e.what());
  }
}

}  // namespace inklearn
