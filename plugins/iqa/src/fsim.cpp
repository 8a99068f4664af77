#include "fsim.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

#include "fft.hpp"
#include "image_ops.hpp"
#include "inklearn/simd/clones.hpp"

namespace inklearn::iqa {

namespace {
constexpr int kScales = 4;
constexpr int kOrientations = 4;
constexpr double kMinWavelength = 6.0;
constexpr double kMult = 2.0;
constexpr double kSigmaOnf = 0.55;  // Kovesi's sigmaOnf: log-Gabor bandwidth
constexpr double kDeltaTheta = 1.2;
constexpr double kNoiseK = 2.0;
constexpr double kPi = 3.14159265358979323846;
constexpr float kEpsF = static_cast<float>(kEps);  // piq's eps where the float passes add it
}  // namespace

/// The frequency-domain filters of one image size, stored in the transposed layout of
/// dft2_transposed (index j * rows + i for frequency (i, j); origin at 0) and rounded to float
/// for the float transforms, and the noise statistics that depend only on them (from the
/// filters in double). Filter index: orientation * kScales + scale.
struct LogGaborBank {
  int rows = 0, cols = 0;
  std::array<std::vector<float>, kScales * kOrientations> filters;
  std::array<double, kOrientations> em_n{};       ///< sum of squared smallest-scale filter
  std::array<double, kOrientations> sum_an2{};    ///< sum over scales and pixels of f_s^2
  std::array<double, kOrientations> sum_ai_aj{};  ///< sum over s < t and pixels of f_s f_t
};

namespace {

/// piq's get_meshgrid coordinate of index i after ifftshift: (i' - n/2) / n for even n,
/// (i' - (n-1)/2) / (n-1) for odd n, with i' = (i + n/2) mod n.
double shifted_frequency(int i, int n) {
  const int j = (i + n / 2) % n;
  return n % 2 == 0 ? (j - n / 2) / static_cast<double>(n) : (j - (n - 1) / 2) / static_cast<double>(n - 1);
}

std::shared_ptr<const LogGaborBank> make_bank(int rows, int cols) {
  auto bank = std::make_shared<LogGaborBank>();
  bank->rows = rows;
  bank->cols = cols;
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  const double theta_sigma = kPi / (kOrientations * kDeltaTheta);
  const double log_sigma2 = 2.0 * std::log(kSigmaOnf) * std::log(kSigmaOnf);
  std::vector<double> radius(n), sin_t(n), cos_t(n), lowpass(n);
  for (int j = 0; j < cols; ++j) {
    const double fy = shifted_frequency(j, cols);
    for (int i = 0; i < rows; ++i) {
      const double fx = shifted_frequency(i, rows);
      const std::size_t t = static_cast<std::size_t>(j) * rows + i;
      const double r = std::sqrt(fx * fx + fy * fy);
      const double theta = std::atan2(-fy, fx);
      radius[t] = r;
      sin_t[t] = std::sin(theta);
      cos_t[t] = std::cos(theta);
      // Butterworth low-pass, cutoff 0.45, order 15: 1 / (1 + (r / 0.45)^30).
      lowpass[t] = 1.0 / (1.0 + std::pow(r / 0.45, 30.0));
    }
  }
  radius[0] = 1.0;
  std::array<std::vector<double>, kScales * kOrientations> filters;
  for (int o = 0; o < kOrientations; ++o) {
    const double angle = o * kPi / kOrientations;
    const double ca = std::cos(angle), sa = std::sin(angle);
    std::vector<double> spread(n);
    for (std::size_t t = 0; t < n; ++t) {
      const double dtheta = std::abs(std::atan2(sin_t[t] * ca - cos_t[t] * sa, cos_t[t] * ca + sin_t[t] * sa));
      spread[t] = std::exp(-dtheta * dtheta / (2.0 * theta_sigma * theta_sigma));
    }
    for (int s = 0; s < kScales; ++s) {
      const double omega0 = 1.0 / (kMinWavelength * std::pow(kMult, s));
      std::vector<double>& f = filters[static_cast<std::size_t>(o * kScales + s)];
      f.resize(n);
      for (std::size_t t = 0; t < n; ++t) {
        const double lr = std::log(radius[t] / omega0);
        f[t] = spread[t] * std::exp(-lr * lr / log_sigma2) * lowpass[t];
      }
      f[0] = 0.0;
    }
  }
  // Noise statistics: the spatial filters are real(ifft2(filter)) * sqrt(N), as in piq (the
  // layout does not matter for these sums).
  const double sqrt_n = std::sqrt(static_cast<double>(n));
  for (int o = 0; o < kOrientations; ++o) {
    std::array<std::vector<double>, kScales> spatial;
    for (int s = 0; s < kScales; ++s) {
      std::vector<double> re = filters[static_cast<std::size_t>(o * kScales + s)], im(n, 0.0);
      dft2_transposed(re, im, cols, rows, true);
      for (double& v : re) v *= sqrt_n;
      spatial[static_cast<std::size_t>(s)] = std::move(re);
    }
    auto dot = [](const std::vector<double>& a, const std::vector<double>& b) {
      double sum = 0.0;
      for (std::size_t k = 0; k < a.size(); ++k) sum += a[k] * b[k];
      return sum;
    };
    const std::vector<double>& smallest = filters[static_cast<std::size_t>(o * kScales)];
    double an2 = 0.0, aiaj = 0.0;
    for (int s = 0; s < kScales; ++s) {
      an2 += dot(spatial[static_cast<std::size_t>(s)], spatial[static_cast<std::size_t>(s)]);
      for (int t = s + 1; t < kScales; ++t)
        aiaj += dot(spatial[static_cast<std::size_t>(s)], spatial[static_cast<std::size_t>(t)]);
    }
    const std::size_t oi = static_cast<std::size_t>(o);
    bank->em_n[oi] = dot(smallest, smallest);
    bank->sum_an2[oi] = an2;
    bank->sum_ai_aj[oi] = aiaj;
  }
  for (std::size_t k = 0; k < filters.size(); ++k) bank->filters[k].assign(filters[k].begin(), filters[k].end());
  return bank;
}

}  // namespace

// External linkage keeps the SIMD clones of phase_congruency dispatched (inklearn/simd/clones.hpp).
namespace detail {

/// Buffers of one phase-congruency evaluation, reused by the calling thread (float: see
/// phase_congruency).
struct Workspace {
  std::vector<float> spec_re, spec_im;                // the image spectrum (transposed)
  std::array<std::vector<float>, kScales> even, odd;  // responses of one orientation
  std::vector<float> sum_e, sum_o, e2n, energy_total, an_total, candidates;
};

/// The k-th smallest of the non-negative floats `v` (as std::nth_element would place at k):
/// their bit patterns order like the values, so one histogram pass over the top 12 bits finds
/// the bucket holding it (an eighth of an octave), and nth_element runs on that bucket only.
float select_nonnegative(const std::vector<float>& v, std::size_t k, std::vector<float>& bucket) {
  constexpr int kShift = 20;
  constexpr std::size_t kBuckets = std::size_t{1} << (32 - kShift);
  // Four interleaved histograms: neighbouring pixels often share a bucket, and one histogram
  // would chain their increments through memory.
  std::array<std::array<std::uint32_t, kBuckets>, 4> partial{};
  auto key = [](float x) { return std::bit_cast<std::uint32_t>(x) >> kShift; };
  const std::size_t n = v.size(), n4 = n - n % 4;
  for (std::size_t i = 0; i < n4; i += 4)
    for (std::size_t j = 0; j < 4; ++j) ++partial[j][key(v[i + j])];
  for (std::size_t i = n4; i < n; ++i) ++partial[0][key(v[i])];
  std::array<std::uint32_t, kBuckets> count;
  for (std::size_t c = 0; c < kBuckets; ++c) count[c] = partial[0][c] + partial[1][c] + partial[2][c] + partial[3][c];
  std::uint32_t b = 0;
  for (; k >= count[b]; ++b) k -= count[b];
  bucket.clear();
  for (const float x : v)
    if (key(x) == b) bucket.push_back(x);
  const auto kth = bucket.begin() + static_cast<std::ptrdiff_t>(k);
  std::nth_element(bucket.begin(), kth, bucket.end());
  return *kth;
}

/// Kovesi's phase congruency (PC_2) as piq computes it, from the spectrum in `ws.spec_re/im`
/// (transposed layout): sum over orientations of the noise-thresholded energy divided by the
/// sum of all amplitudes. Writes the rows x cols map to `pc`. Per orientation: the four inverse
/// transforms (filter applied inside the FFT) with their sums, the noise threshold, then one
/// pass for the energy. The transforms and the per-pixel passes run in float (see
/// docs/metrics.md: FSIM changes < 1e-6); the noise threshold and the final ratio in double.
INKLEARN_SIMD_CLONES
void phase_congruency(Workspace& ws, const LogGaborBank& bank, cv::Mat& pc) {
  const int rows = bank.rows, cols = bank.cols;
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  for (auto* v : {&ws.sum_e, &ws.sum_o, &ws.e2n}) v->resize(n);
  ws.energy_total.assign(n, 0.0f);
  ws.an_total.assign(n, 0.0f);
  float* et = ws.energy_total.data();
  float* an = ws.an_total.data();
  float* se = ws.sum_e.data();
  float* so = ws.sum_o.data();
  float* e2n = ws.e2n.data();
  for (int o = 0; o < kOrientations; ++o) {
    for (int s = 0; s < kScales; ++s) {
      std::vector<float>& er = ws.even[static_cast<std::size_t>(s)];
      std::vector<float>& ei = ws.odd[static_cast<std::size_t>(s)];
      er.resize(n);
      ei.resize(n);
      // Back to the natural rows x cols layout.
      dft2_transposed(ws.spec_re.data(), ws.spec_im.data(),
                      bank.filters[static_cast<std::size_t>(o * kScales + s)].data(), cols, rows, true, er.data(),
                      ei.data());
      const float* e = er.data();
      const float* od = ei.data();
      if (s == 0) {
#pragma GCC ivdep
        for (std::size_t k = 0; k < n; ++k) {
          const float amplitude2 = e[k] * e[k] + od[k] * od[k];
          se[k] = e[k];
          so[k] = od[k];
          an[k] += std::sqrt(amplitude2);
          e2n[k] = amplitude2;
        }
      } else {
#pragma GCC ivdep
        for (std::size_t k = 0; k < n; ++k) {
          se[k] += e[k];
          so[k] += od[k];
          an[k] += std::sqrt(e[k] * e[k] + od[k] * od[k]);
        }
      }
    }
    // Noise threshold from the median squared amplitude at the smallest scale (torch.median:
    // the lower middle value for an even count).
    const float median = select_nonnegative(ws.e2n, (n - 1) / 2, ws.candidates);
    const double mean_e2n = -static_cast<double>(median) / std::log(0.5);
    const std::size_t oi = static_cast<std::size_t>(o);
    const double noise_power = mean_e2n / bank.em_n[oi];
    const double noise_energy2 = 2.0 * noise_power * bank.sum_an2[oi] + 4.0 * noise_power * bank.sum_ai_aj[oi];
    const double tau = std::sqrt(noise_energy2 / 2.0);
    const float threshold =
        static_cast<float>((tau * std::sqrt(kPi / 2.0) + kNoiseK * std::sqrt((2.0 - kPi / 2.0) * tau * tau)) / 1.7);
    // Energy along the unit mean-phase vector (sum_e, sum_o) / |.|, minus the threshold.
    const float* e0 = ws.even[0].data();
    const float* e1 = ws.even[1].data();
    const float* e2 = ws.even[2].data();
    const float* e3 = ws.even[3].data();
    const float* o0 = ws.odd[0].data();
    const float* o1 = ws.odd[1].data();
    const float* o2 = ws.odd[2].data();
    const float* o3 = ws.odd[3].data();
    static_assert(kScales == 4, "the energy pass reads four scales");
#pragma GCC ivdep
    for (std::size_t k = 0; k < n; ++k) {
      const float x_energy = std::sqrt(se[k] * se[k] + so[k] * so[k]) + kEpsF;
      const float ue = se[k] / x_energy, uo = so[k] / x_energy;
      float energy = 0.0f;
      energy += e0[k] * ue + o0[k] * uo - std::abs(e0[k] * uo - o0[k] * ue);
      energy += e1[k] * ue + o1[k] * uo - std::abs(e1[k] * uo - o1[k] * ue);
      energy += e2[k] * ue + o2[k] * uo - std::abs(e2[k] * uo - o2[k] * ue);
      energy += e3[k] * ue + o3[k] * uo - std::abs(e3[k] * uo - o3[k] * ue);
      et[k] += std::max(energy - threshold, 0.0f);
    }
  }
  pc.create(rows, cols, CV_64F);
  double* out = pc.ptr<double>();
  for (std::size_t k = 0; k < n; ++k)
    out[k] = (static_cast<double>(et[k]) + kEps) / (static_cast<double>(an[k]) + kEps);
}

/// FSIM's pooling: sum of S_PC S_G PC_max over sum of PC_max (sums in SIMD lanes).
INKLEARN_SIMD_CLONES
double fsim_pooling(const double* px, const double* py, const double* gx, const double* gy, std::size_t n) {
  constexpr double t1 = 0.85, t2 = 160.0;
  double num = 0.0, den = 0.0;
#pragma omp simd reduction(+ : num, den)
  for (std::size_t k = 0; k < n; ++k) {
    const double pc_sim = (2.0 * px[k] * py[k] + t1) / (px[k] * px[k] + py[k] * py[k] + t1);
    const double gm_sim = (2.0 * gx[k] * gy[k] + t2) / (gx[k] * gx[k] + gy[k] * gy[k] + t2);
    const double pc_max = std::max(px[k], py[k]);
    num += gm_sim * pc_sim * pc_max;
    den += pc_max;
  }
  return num / den;
}

}  // namespace detail

namespace {

/// Phase congruency of one image: the forward transform of the real image, its spectrum made
/// exactly Hermitian, then the filter bank (phase_congruency).
void phase_congruency_of(const cv::Mat& x, const LogGaborBank& bank, cv::Mat& pc) {
  thread_local detail::Workspace ws;
  thread_local std::vector<float> zr, zi;
  const int rows = x.rows, cols = x.cols;
  const std::size_t n = x.total();
  // Every filter is 0 at frequency 0, so the mean can be removed first: the float transform's
  // rounding then scales with the image's contrast, not with its (white) background level.
  const double mx = cv::mean(x)[0];
  zr.resize(n);
  zi.assign(n, 0.0f);
  const double* px = x.ptr<double>();
  for (std::size_t k = 0; k < n; ++k) zr[k] = static_cast<float>(px[k] - mx);
  dft2_transposed(zr, zi, rows, cols, false);
  ws.spec_re.resize(n);
  ws.spec_im.resize(n);
  // X(k) = (Z(k) + conj Z(-k)) / 2: the spectrum of the real image without the transform's
  // rounding in its anti-Hermitian part.
  for (int j = 0; j < cols; ++j) {
    const int nj = (cols - j) % cols;
    for (int i = 0; i < rows; ++i) {
      const std::size_t t = static_cast<std::size_t>(j) * rows + i;
      const std::size_t m = static_cast<std::size_t>(nj) * rows + static_cast<std::size_t>((rows - i) % rows);
      ws.spec_re[t] = 0.5f * (zr[t] + zr[m]);
      ws.spec_im[t] = 0.5f * (zi[t] - zi[m]);
    }
  }
  detail::phase_congruency(ws, bank, pc);
}

/// What FSIM computes from one (pooled) image alone: its phase congruency and gradient magnitude.
struct FsimSide {
  cv::Mat image;  ///< the pooled image they were computed from
  cv::Mat pc, gm;
};

void fsim_side(const cv::Mat& x, const LogGaborBank& bank, FsimSide& side) {
  phase_congruency_of(x, bank, side.pc);
  scharr_magnitude(x, side.gm);
}

}  // namespace

namespace {

constexpr std::size_t kCachedBanks = 4;

// The bank of one image size, built on first use; the most recently used sizes are kept.
std::shared_ptr<const LogGaborBank> bank_for(int rows, int cols) {
  static std::mutex mutex;
  static std::vector<std::shared_ptr<const LogGaborBank>> banks;  // most recent last
  const std::lock_guard<std::mutex> lock(mutex);
  const auto hit =
      std::find_if(banks.begin(), banks.end(), [&](const auto& b) { return b->rows == rows && b->cols == cols; });
  std::shared_ptr<const LogGaborBank> bank = hit != banks.end() ? *hit : make_bank(rows, cols);
  if (hit != banks.end())
    banks.erase(hit);
  else if (banks.size() == kCachedBanks)
    banks.erase(banks.begin());
  banks.push_back(bank);
  return bank;
}

}  // namespace

double fsim(const cv::Mat& ref, const cv::Mat& dist) {
  const int f = std::max(1, round_half_even(std::min(ref.rows, ref.cols) / 256.0));
  const cv::Mat x = average_pool(ref, f), y = average_pool(dist, f);
  const auto bank = bank_for(x.rows, x.cols);
  // The reference's side is kept per thread and reused while the reference stays the same (a
  // study's variants of one character compare their renderings with one demonstration). It is
  // computed from the reference alone, so a reused side has the same bits as a new one.
  thread_local FsimSide reference, test;
  if (!same_pixels(reference.image, x)) {
    fsim_side(x, *bank, reference);
    x.copyTo(reference.image);
  }
  fsim_side(y, *bank, test);
  return detail::fsim_pooling(reference.pc.ptr<double>(), test.pc.ptr<double>(), reference.gm.ptr<double>(),
                              test.gm.ptr<double>(), x.total());
}

}  // namespace inklearn::iqa
