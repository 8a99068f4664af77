#include "fsim.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "fft.hpp"
#include "image_ops.hpp"

namespace inklearn::iqa {

namespace {
constexpr int kScales = 4;
constexpr int kOrientations = 4;
constexpr double kMinWavelength = 6.0;
constexpr double kMult = 2.0;
constexpr double kSigmaF = 0.55;
constexpr double kDeltaTheta = 1.2;
constexpr double kNoiseK = 2.0;
constexpr double kPi = 3.14159265358979323846;
constexpr double kEps = std::numeric_limits<double>::epsilon();
}  // namespace

/// The frequency-domain filters of one image size (origin at [0, 0]) and the noise statistics
/// that depend only on them. Filter index: orientation * kScales + scale.
struct LogGaborBank {
  int rows = 0, cols = 0;
  std::array<cv::Mat, kScales * kOrientations> filters;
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
  const double theta_sigma = kPi / (kOrientations * kDeltaTheta);
  const double log_sigma2 = 2.0 * std::log(kSigmaF) * std::log(kSigmaF);
  cv::Mat radius(rows, cols, CV_64F), sin_t(rows, cols, CV_64F), cos_t(rows, cols, CV_64F), lowpass(rows, cols, CV_64F);
  for (int i = 0; i < rows; ++i) {
    const double fx = shifted_frequency(i, rows);
    for (int j = 0; j < cols; ++j) {
      const double fy = shifted_frequency(j, cols);
      const double r = std::sqrt(fx * fx + fy * fy);
      const double theta = std::atan2(-fy, fx);
      radius.at<double>(i, j) = r;
      sin_t.at<double>(i, j) = std::sin(theta);
      cos_t.at<double>(i, j) = std::cos(theta);
      // Butterworth low-pass, cutoff 0.45, order 15: 1 / (1 + (r / 0.45)^30).
      lowpass.at<double>(i, j) = 1.0 / (1.0 + std::pow(r / 0.45, 30.0));
    }
  }
  radius.at<double>(0, 0) = 1.0;
  for (int o = 0; o < kOrientations; ++o) {
    const double angle = o * kPi / kOrientations;
    const double ca = std::cos(angle), sa = std::sin(angle);
    for (int s = 0; s < kScales; ++s) {
      const double omega0 = 1.0 / (kMinWavelength * std::pow(kMult, s));
      cv::Mat f(rows, cols, CV_64F);
      for (int i = 0; i < rows; ++i)
        for (int j = 0; j < cols; ++j) {
          const double st = sin_t.at<double>(i, j), ct = cos_t.at<double>(i, j);
          const double dtheta = std::abs(std::atan2(st * ca - ct * sa, ct * ca + st * sa));
          const double spread = std::exp(-dtheta * dtheta / (2.0 * theta_sigma * theta_sigma));
          const double lr = std::log(radius.at<double>(i, j) / omega0);
          f.at<double>(i, j) = spread * std::exp(-lr * lr / log_sigma2) * lowpass.at<double>(i, j);
        }
      f.at<double>(0, 0) = 0.0;
      bank->filters[static_cast<std::size_t>(o * kScales + s)] = f;
    }
  }
  // Noise statistics: the spatial filters are real(ifft2(filter)) * sqrt(N), as in piq.
  const double sqrt_n = std::sqrt(static_cast<double>(rows) * cols);
  for (int o = 0; o < kOrientations; ++o) {
    std::array<cv::Mat, kScales> spatial;
    for (int s = 0; s < kScales; ++s) {
      const cv::Mat& f = bank->filters[static_cast<std::size_t>(o * kScales + s)];
      spatial[static_cast<std::size_t>(s)] = inverse_dft_real_part(f) * sqrt_n;
    }
    bank->em_n[static_cast<std::size_t>(o)] = cv::sum(bank->filters[static_cast<std::size_t>(o * kScales)].mul(
        bank->filters[static_cast<std::size_t>(o * kScales)]))[0];
    double an2 = 0.0, aiaj = 0.0;
    for (int s = 0; s < kScales; ++s) {
      an2 += spatial[static_cast<std::size_t>(s)].dot(spatial[static_cast<std::size_t>(s)]);
      for (int t = s + 1; t < kScales; ++t) aiaj += spatial[static_cast<std::size_t>(s)].dot(spatial[static_cast<std::size_t>(t)]);
    }
    bank->sum_an2[static_cast<std::size_t>(o)] = an2;
    bank->sum_ai_aj[static_cast<std::size_t>(o)] = aiaj;
  }
  return bank;
}

/// Kovesi's phase congruency (PC_2) as piq computes it: sum over orientations of the
/// noise-thresholded energy divided by the sum of all amplitudes.
cv::Mat phase_congruency(const cv::Mat& img, const LogGaborBank& bank) {
  const int rows = img.rows, cols = img.cols;
  const std::size_t n = img.total();
  const cv::Mat spectrum = forward_dft(img);
  std::array<cv::Mat, kScales> eo;  // complex responses of one orientation, CV_64FC2
  cv::Mat energy_total(rows, cols, CV_64F, cv::Scalar(0)), an_total(rows, cols, CV_64F, cv::Scalar(0));
  cv::Mat sum_e(rows, cols, CV_64F), sum_o(rows, cols, CV_64F);
  std::vector<double> e2n(n);
  for (int o = 0; o < kOrientations; ++o) {
    sum_e.setTo(0);
    sum_o.setTo(0);
    for (int s = 0; s < kScales; ++s) {
      cv::Mat& r = eo[static_cast<std::size_t>(s)];
      inverse_dft_filtered(spectrum, bank.filters[static_cast<std::size_t>(o * kScales + s)], r);
      const auto* c = r.ptr<cv::Vec2d>();
      double* se = sum_e.ptr<double>();
      double* so = sum_o.ptr<double>();
      double* an = an_total.ptr<double>();
      for (std::size_t k = 0; k < n; ++k) {
        const double e = c[k][0], od = c[k][1];
        se[k] += e;
        so[k] += od;
        an[k] += std::sqrt(e * e + od * od);
        if (s == 0) e2n[k] = e * e + od * od;
      }
    }
    // Noise threshold from the median squared amplitude at the smallest scale (torch.median:
    // the lower middle value for an even count).
    const auto mid = e2n.begin() + static_cast<std::ptrdiff_t>((n - 1) / 2);
    std::nth_element(e2n.begin(), mid, e2n.end());
    const double mean_e2n = -*mid / std::log(0.5);
    const std::size_t oi = static_cast<std::size_t>(o);
    const double noise_power = mean_e2n / bank.em_n[oi];
    const double noise_energy2 = 2.0 * noise_power * bank.sum_an2[oi] + 4.0 * noise_power * bank.sum_ai_aj[oi];
    const double tau = std::sqrt(noise_energy2 / 2.0);
    const double threshold =
        (tau * std::sqrt(kPi / 2.0) + kNoiseK * std::sqrt((2.0 - kPi / 2.0) * tau * tau)) / 1.7;
    const double* se = sum_e.ptr<double>();
    const double* so = sum_o.ptr<double>();
    double* et = energy_total.ptr<double>();
    for (std::size_t k = 0; k < n; ++k) {
      const double x_energy = std::sqrt(se[k] * se[k] + so[k] * so[k]) + kEps;
      const double me = se[k] / x_energy, mo = so[k] / x_energy;
      double energy = 0.0;
      for (int s = 0; s < kScales; ++s) {
        const cv::Vec2d c = eo[static_cast<std::size_t>(s)].ptr<cv::Vec2d>()[k];
        energy += c[0] * me + c[1] * mo - std::abs(c[0] * mo - c[1] * me);
      }
      et[k] += std::max(energy - threshold, 0.0);
    }
  }
  cv::Mat pc(rows, cols, CV_64F);
  for (std::size_t k = 0; k < n; ++k)
    pc.ptr<double>()[k] = (energy_total.ptr<double>()[k] + kEps) / (an_total.ptr<double>()[k] + kEps);
  return pc;
}

}  // namespace

Fsim::Fsim() = default;
Fsim::~Fsim() = default;

std::shared_ptr<const LogGaborBank> Fsim::bank_for(int rows, int cols) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!bank_ || bank_->rows != rows || bank_->cols != cols) bank_ = make_bank(rows, cols);
  return bank_;
}

double Fsim::operator()(const cv::Mat& ref, const cv::Mat& dist) const {
  const int f = std::max(1, round_half_even(std::min(ref.rows, ref.cols) / 256.0));
  const cv::Mat x = average_pool(ref, f), y = average_pool(dist, f);
  const auto bank = bank_for(x.rows, x.cols);
  const cv::Mat pc_x = phase_congruency(x, *bank), pc_y = phase_congruency(y, *bank);
  const cv::Mat gm_x = scharr_magnitude(x), gm_y = scharr_magnitude(y);
  cv::Mat pc_sim, gm_sim;
  similarity_map(pc_x, pc_y, 0.85, pc_sim);
  similarity_map(gm_x, gm_y, 160.0, gm_sim);
  double num = 0.0, den = 0.0;
  for (std::size_t k = 0; k < x.total(); ++k) {
    const double pc_max = std::max(pc_x.ptr<double>()[k], pc_y.ptr<double>()[k]);
    num += gm_sim.ptr<double>()[k] * pc_sim.ptr<double>()[k] * pc_max;
    den += pc_max;
  }
  return num / den;
}

}  // namespace inklearn::iqa
