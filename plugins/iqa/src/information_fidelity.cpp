#include "information_fidelity.hpp"

#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "inklearn/core/errors.hpp"
#include "simd.hpp"
#include "steerable_pyramid.hpp"

namespace inklearn::iqa {
namespace {

constexpr int kM = 3;                 // GSM block side
constexpr int kDim = kM * kM;         // GSM vector length
constexpr double kTol = 1e-15;        // the release code's variance tolerance
constexpr double kSigmaN2 = 0.4;      // VIF's visual noise variance
constexpr double kIfcFloor = 1e-10;   // IFC's guard added to sigma_v^2
using Matrix9 = Eigen::Matrix<double, kDim, kDim>;
using Vector9 = Eigen::Matrix<double, kDim, 1>;

/// One subband of the release list: pyramid level (1 = finest) and which band.
struct SubbandRef {
  int level;
  bool band4;
};
/// Subbands [4 7 10 13 16 19 22 25] of ind2wtree's ordering (coarse to fine; at each level
/// band 4 comes before band 1).
constexpr std::array<SubbandRef, 8> kSubbands = {{{4, true}, {4, false}, {3, true}, {3, false},
                                                  {2, true}, {2, false}, {1, true}, {1, false}}};

/// Window side 2^lev + 1 with the release code's lev = ceil((sub - 1) / 6) = 5 - level.
int window_side(int level) { return (1 << (5 - level)) + 1; }
/// Blocks dropped at each border: ceil(((win - 1) / 2) / M).
int border_blocks(int level) { return ((window_side(level) - 1) / 2 + kM - 1) / kM; }

/// Per subband, restricted to the valid blocks: channel gain g, channel noise variance vv,
/// GSM multiplier field ss and the eigenvalues of the reference block covariance.
struct SubbandStats {
  cv::Mat g, vv, ss;
  Vector9 lambda;
};

/// Sums over win x win windows whose centres are the block centres (1 + M*b) of the cropped
/// subband; `padded` is the subband reflected by (win - 1) / 2 on every side.
cv::Mat block_window_sums(const cv::Mat& padded, int win, int blocks_y, int blocks_x) {
  const int start = kM / 2;
  cv::Mat horizontal(padded.rows, blocks_x, CV_64F);
  for (int r = 0; r < padded.rows; ++r) {
    const double* in = padded.ptr<double>(r);
    double* out = horizontal.ptr<double>(r);
    for (int b = 0; b < blocks_x; ++b) {
      double s = 0.0;
      for (int j = 0; j < win; ++j) s += in[start + kM * b + j];
      out[b] = s;
    }
  }
  cv::Mat out(blocks_y, blocks_x, CV_64F, cv::Scalar(0));
  for (int b = 0; b < blocks_y; ++b) {
    double* o = out.ptr<double>(b);
    for (int i = 0; i < win; ++i) {
      const double* in = horizontal.ptr<double>(start + kM * b + i);
      for (int x = 0; x < blocks_x; ++x) o[x] += in[x];
    }
  }
  return out;
}

/// vifsub_est_M: least-squares gain g and residual variance vv of dist = g * ref + v per block.
void estimate_channel(const cv::Mat& y, const cv::Mat& yn, int win, cv::Mat& g, cv::Mat& vv) {
  const int h = (win - 1) / 2;
  const int by = y.rows / kM, bx = y.cols / kM;
  cv::Mat py, pn;
  cv::copyMakeBorder(y, py, h, h, h, h, cv::BORDER_REFLECT_101);
  cv::copyMakeBorder(yn, pn, h, h, h, h, cv::BORDER_REFLECT_101);
  const double n = static_cast<double>(win) * win;
  const cv::Mat sx = block_window_sums(py, win, by, bx), sy = block_window_sums(pn, win, by, bx);
  const cv::Mat sxy = block_window_sums(py.mul(pn), win, by, bx);
  const cv::Mat sxx = block_window_sums(py.mul(py), win, by, bx), syy = block_window_sums(pn.mul(pn), win, by, bx);
  g.create(by, bx, CV_64F);
  vv.create(by, bx, CV_64F);
  for (std::size_t k = 0; k < sx.total(); ++k) {
    const double mx = sx.ptr<double>()[k] / n, my = sy.ptr<double>()[k] / n;
    const double cov = sxy.ptr<double>()[k] - n * mx * my;
    const double ssx = std::max(sxx.ptr<double>()[k] - n * mx * mx, 0.0);
    const double ssy = std::max(syy.ptr<double>()[k] - n * my * my, 0.0);
    double gk = cov / (ssx + kTol);
    double vk = (ssy - gk * cov) / n;
    if (ssx < kTol) {
      gk = 0.0;
      vk = ssy;
    }
    if (ssy < kTol) {
      gk = 0.0;
      vk = 0.0;
    }
    if (gk < 0.0) {
      vk = ssy;
      gk = 0.0;
    }
    if (vk <= kTol) vk = kTol;
    g.ptr<double>()[k] = gk;
    vv.ptr<double>()[k] = vk;
  }
}

}  // namespace

// External linkage keeps the SIMD clones of reference_gsm dispatched (simd.hpp).
namespace detail {

/// refparams_vecgsm: covariance of all (overlapping) M x M blocks of the reference subband, its
/// eigenvalues, and the multiplier field s^2 = x' C^-1 x / M^2 on the non-overlapping blocks.
INKLEARN_IQA_CLONES
void reference_gsm(const cv::Mat& y, cv::Mat& ss, Vector9& lambda) {
  const int rows = y.rows - kM + 1, cols = y.cols - kM + 1;
  const double count = static_cast<double>(rows) * cols;
  // Component a = j * M + k holds the pixel at row offset k, column offset j of a block.
  std::array<double, kDim> mean{};
  for (int a = 0; a < kDim; ++a) {
    const int k = a % kM, j = a / kM;
    double s = 0.0;
    for (int r = 0; r < rows; ++r) {
      const double* p = y.ptr<double>(r + k) + j;
      for (int c = 0; c < cols; ++c) s += p[c];
    }
    mean[static_cast<std::size_t>(a)] = s / count;
  }
  Matrix9 cu;
  for (int a = 0; a < kDim; ++a)
    for (int b = a; b < kDim; ++b) {
      const double ma = mean[static_cast<std::size_t>(a)], mb = mean[static_cast<std::size_t>(b)];
      double s = 0.0;
      for (int r = 0; r < rows; ++r) {
        const double* pa = y.ptr<double>(r + a % kM) + a / kM;
        const double* pb = y.ptr<double>(r + b % kM) + b / kM;
        for (int c = 0; c < cols; ++c) s += (pa[c] - ma) * (pb[c] - mb);
      }
      cu(a, b) = cu(b, a) = s / count;
    }
  const Matrix9 inv = cu.inverse();
  ss.create(y.rows / kM, y.cols / kM, CV_64F);
  for (int bi = 0; bi < ss.rows; ++bi)
    for (int bj = 0; bj < ss.cols; ++bj) {
      Vector9 v;
      for (int a = 0; a < kDim; ++a) v(a) = y.at<double>(bi * kM + a % kM, bj * kM + a / kM);
      ss.at<double>(bi, bj) = v.dot(inv * v) / kDim;
    }
  lambda = Eigen::SelfAdjointEigenSolver<Matrix9>(cu, Eigen::EigenvaluesOnly).eigenvalues();
}

}  // namespace detail

namespace {

/// Whether an image side survives the analysis: every level wider than the widest pyramid
/// kernel radius (4), its cropped subband wider than the window radius, >= 1 valid block.
bool analysable(int side) {
  int s = side;
  for (int level = 1; level <= kPyramidLevels; ++level) {
    const int cropped = s / kM * kM;
    if (s <= 4 || cropped <= (window_side(level) - 1) / 2 || cropped / kM - 2 * border_blocks(level) < 1)
      return false;
    s = (s + 1) / 2;
  }
  return true;
}

std::vector<SubbandStats> analyse(const cv::Mat& ref, const cv::Mat& dist) {
  const int min_side = information_fidelity_min_side();
  if (ref.rows < min_side || ref.cols < min_side)
    throw DataError("VIF/IFC need images of at least " + std::to_string(min_side) + "x" +
                    std::to_string(min_side) + " pixels (4 pyramid levels), got " + std::to_string(ref.cols) +
                    "x" + std::to_string(ref.rows));
  thread_local std::vector<PyramidLevel> pr, pd;
  steerable_pyramid_bands(ref, pr);
  steerable_pyramid_bands(dist, pd);
  std::vector<SubbandStats> stats;
  stats.reserve(kSubbands.size());
  for (const SubbandRef& sub : kSubbands) {
    const PyramidLevel& lr = pr[static_cast<std::size_t>(sub.level - 1)];
    const PyramidLevel& ld = pd[static_cast<std::size_t>(sub.level - 1)];
    const cv::Mat& band_r = sub.band4 ? lr.band4 : lr.band1;
    const cv::Mat& band_d = sub.band4 ? ld.band4 : ld.band1;
    const cv::Rect crop(0, 0, band_r.cols / kM * kM, band_r.rows / kM * kM);
    const cv::Mat y = band_r(crop), yn = band_d(crop);
    SubbandStats s;
    cv::Mat g, vv, ss;
    estimate_channel(y, yn, window_side(sub.level), g, vv);
    detail::reference_gsm(y, ss, s.lambda);
    const int off = border_blocks(sub.level);
    const cv::Rect valid(off, off, g.cols - 2 * off, g.rows - 2 * off);
    s.g = g(valid);
    s.vv = vv(valid);
    s.ss = ss(valid);
    stats.push_back(std::move(s));
  }
  return stats;
}

}  // namespace

int information_fidelity_min_side() {
  static const int side = [] {
    int s = 1;
    while (!analysable(s)) ++s;
    return s;
  }();
  return side;
}

double vif(const cv::Mat& ref, const cv::Mat& dist) {
  double num = 0.0, den = 0.0;
  for (const SubbandStats& s : analyse(ref, dist))
    for (int j = 0; j < kDim; ++j) {
      const double lambda = s.lambda(j);
      for (int r = 0; r < s.g.rows; ++r)
        for (int c = 0; c < s.g.cols; ++c) {
          const double g = s.g.at<double>(r, c), ss = s.ss.at<double>(r, c);
          num += std::log2(1.0 + g * g * ss * lambda / (s.vv.at<double>(r, c) + kSigmaN2));
          den += std::log2(1.0 + ss * lambda / kSigmaN2);
        }
    }
  return num / den;
}

double ifc(const cv::Mat& ref, const cv::Mat& dist) {
  double sum = 0.0;
  for (const SubbandStats& s : analyse(ref, dist))
    for (int j = 0; j < kDim; ++j) {
      const double lambda = s.lambda(j);
      for (int r = 0; r < s.g.rows; ++r)
        for (int c = 0; c < s.g.cols; ++c) {
          const double g = s.g.at<double>(r, c);
          sum += std::log2(1.0 + g * g * s.ss.at<double>(r, c) * lambda / (s.vv.at<double>(r, c) + kIfcFloor));
        }
    }
  return sum / (static_cast<double>(ref.rows) * ref.cols);
}

}  // namespace inklearn::iqa
