// CPD E-step (Myronenko & Song 2010, eq. 7), fused per data point, float lanes, compiled for
// AVX2 and AVX-512 besides the baseline (function clones chosen at load time).
#include "estep.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace inklearn::registration::detail {
namespace {

#define INKLEARN_ESTEP_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))

// exp(x) for x <= 0 (clamped at -87): 2^round(t) times a degree-6 Taylor polynomial of 2^f on
// |f| <= 1/2 (relative error below 3e-7); a plain expression, so the loops below vectorise.
inline float exp_neg(float x) {
  const float t = std::max(x, -87.0F) * std::numbers::log2e_v<float>;
  const float n = std::nearbyint(t);
  const float f = (t - n) * std::numbers::ln2_v<float>;
  const float p = 1.0F + f * (1.0F + f * (0.5F + f * (1.0F / 6 + f * (1.0F / 24 + f * (1.0F / 120 + f / 720)))));
  const auto bits = static_cast<std::int32_t>(n + 127.0F) << 23;
  return p * std::bit_cast<float>(bits);
}

INKLEARN_ESTEP_CLONES
void accumulate(const float* yu, const float* yv, int m, const Points& x, float k, float c, float* column, float* p1,
                float* pxu, float* pxv, double* pt1) {
  for (Eigen::Index n = 0; n < x.rows(); ++n) {
    const auto xu = static_cast<float>(x(n, 0));
    const auto xv = static_cast<float>(x(n, 1));
    float sum = 0;
#pragma omp simd reduction(+ : sum)
    for (int i = 0; i < m; ++i) {
      const float du = yu[i] - xu;
      const float dv = yv[i] - xv;
      column[i] = exp_neg(-k * (du * du + dv * dv));
      sum += column[i];
    }
    const float inv = 1.0F / (sum + c);
#pragma omp simd
    for (int i = 0; i < m; ++i) {
      const float pi = column[i] * inv;
      p1[i] += pi;
      pxu[i] += pi * xu;
      pxv[i] += pi * xv;
    }
    pt1[n] = sum * inv;
  }
}

}  // namespace

void Estep::run(const Points& x, const Points& y, double sigma2, double w) {
  const auto m = static_cast<int>(y.rows());
  const auto um = static_cast<std::size_t>(m);
  yu_.resize(um);
  yv_.resize(um);
  column_.resize(um);
  p1_.assign(um, 0.0F);
  pxu_.assign(um, 0.0F);
  pxv_.assign(um, 0.0F);
  for (int i = 0; i < m; ++i) {
    yu_[static_cast<std::size_t>(i)] = static_cast<float>(y(i, 0));
    yv_[static_cast<std::size_t>(i)] = static_cast<float>(y(i, 1));
  }
  pt1.resize(x.rows());
  const double c =
      2.0 * std::numbers::pi * sigma2 * w / (1.0 - w) * static_cast<double>(m) / static_cast<double>(x.rows());
  accumulate(yu_.data(), yv_.data(), m, x, static_cast<float>(1.0 / (2.0 * sigma2)), static_cast<float>(c),
             column_.data(), p1_.data(), pxu_.data(), pxv_.data(), pt1.data());
  p1.resize(m);
  px.resize(m, 2);
  for (int i = 0; i < m; ++i) {
    const auto s = static_cast<std::size_t>(i);
    p1(i) = p1_[s];
    px(i, 0) = pxu_[s];
    px(i, 1) = pxv_[s];
  }
  np = p1.sum();
}

double update_sigma2(const Estep& e, const Points& x, const Points& ty, double floor) {
  const double sx = e.pt1.dot(x.rowwise().squaredNorm());
  const double sy = e.p1.dot(ty.rowwise().squaredNorm());
  const double cross = (e.px.array() * ty.array()).sum();
  const double s2 = (sx - 2.0 * cross + sy) / (2.0 * e.np);
  return std::isfinite(s2) ? std::max(s2, floor) : floor;
}

}  // namespace inklearn::registration::detail
