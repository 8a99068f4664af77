#include "information_fidelity.hpp"

#include <array>
#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "image_ops.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/simd/clones.hpp"
#include "steerable_pyramid.hpp"

namespace inklearn::iqa {
namespace {

constexpr int kM = 3;                // GSM block side
constexpr int kDim = kM * kM;        // GSM vector length
constexpr double kTol = 1e-15;       // the release code's variance tolerance
constexpr double kSigmaN2 = 0.4;     // VIF's visual noise variance
constexpr double kIfcFloor = 1e-10;  // IFC's guard added to sigma_v^2
using Matrix9 = Eigen::Matrix<double, kDim, kDim>;
using Vector9 = Eigen::Matrix<double, kDim, 1>;

/// One subband of the release list: pyramid level (1 = finest) and which band.
struct SubbandRef {
  int level;
  bool band4;
};
/// Subbands [4 7 10 13 16 19 22 25] of ind2wtree's ordering (coarse to fine; at each level
/// band 4 comes before band 1).
constexpr std::array<SubbandRef, 8> kSubbands = {
    {{4, true}, {4, false}, {3, true}, {3, false}, {2, true}, {2, false}, {1, true}, {1, false}}};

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

/// A sum of base-2 logarithms with one logarithm per run of factors: the values are multiplied
/// while the product stays within 2^-500 .. 2^500 (so it can neither overflow nor underflow), and
/// the product's logarithm is added when it leaves that range and at the end. A value outside it
/// (or not finite) has its own logarithm. The same sum to rounding (about one unit in the last
/// place of each product's logarithm) at a fraction of the logarithms: VIF and IFC sum one per
/// GSM coefficient.
class Log2Sum {
 public:
  void add(double x) {
    if (!(x < kHigh && x > kLow)) {
      sum_ += std::log2(x);
      return;
    }
    if (!(product_ < kHigh && product_ > kLow)) flush();
    product_ *= x;
  }
  double total() {
    flush();
    return sum_;
  }

 private:
  static constexpr double kHigh = 0x1p500, kLow = 0x1p-500;
  void flush() {
    sum_ += std::log2(product_);
    product_ = 1.0;
  }
  double product_ = 1.0, sum_ = 0.0;
};

/// The statistics of a pair, and VIF's denominator (the reference's information, which depends
/// on the reference alone).
struct Analysis {
  std::vector<SubbandStats> subbands;
  double reference_information = 0.0;
};

}  // namespace

// External linkage keeps the SIMD clones dispatched (inklearn/simd/clones.hpp).
namespace detail {

/// vifsub_est_M: least-squares gain g and residual variance vv of dist = g * ref + v per block,
/// from the sums of x, y, xy, xx, yy over the win x win windows centred on the block centres
/// (1 + M b) of the subbands reflected by (win - 1) / 2 (reflect1). The sums run down the window's
/// rows first (vectorised over the columns), then along each block row.
INKLEARN_SIMD_CLONES
void estimate_channel(const cv::Mat& y, const cv::Mat& yn, int win, cv::Mat& g, cv::Mat& vv) {
  const int h = (win - 1) / 2, start = kM / 2;
  const int by = y.rows / kM, bx = y.cols / kM;
  thread_local std::vector<double> px_buffer, py_buffer, column_buffer;
  cv::Mat px = plane(px_buffer, y.rows + 2 * h, y.cols + 2 * h);
  cv::Mat py = plane(py_buffer, y.rows + 2 * h, y.cols + 2 * h);
  cv::copyMakeBorder(y, px, h, h, h, h, cv::BORDER_REFLECT_101);
  cv::copyMakeBorder(yn, py, h, h, h, h, cv::BORDER_REFLECT_101);
  const int width = px.cols;
  // Column sums over one block row's window of x, y, xy, xx, yy.
  cv::Mat columns = plane(column_buffer, 5, width);
  double* cx = columns.ptr<double>(0);
  double* cy = columns.ptr<double>(1);
  double* cxy = columns.ptr<double>(2);
  double* cxx = columns.ptr<double>(3);
  double* cyy = columns.ptr<double>(4);
  const double n = static_cast<double>(win) * win;
  g.create(by, bx, CV_64F);
  vv.create(by, bx, CV_64F);
  for (int b = 0; b < by; ++b) {
    columns.setTo(0.0);
    for (int i = 0; i < win; ++i) {
      const double* a = px.ptr<double>(start + kM * b + i);
      const double* d = py.ptr<double>(start + kM * b + i);
#pragma GCC ivdep
      for (int c = 0; c < width; ++c) {
        cx[c] += a[c];
        cy[c] += d[c];
        cxy[c] += a[c] * d[c];
        cxx[c] += a[c] * a[c];
        cyy[c] += d[c] * d[c];
      }
    }
    double* gr = g.ptr<double>(b);
    double* vr = vv.ptr<double>(b);
    for (int k = 0; k < bx; ++k) {
      double sx = 0.0, sy = 0.0, sxy = 0.0, sxx = 0.0, syy = 0.0;
      for (int j = start + kM * k; j < start + kM * k + win; ++j) {
        sx += cx[j];
        sy += cy[j];
        sxy += cxy[j];
        sxx += cxx[j];
        syy += cyy[j];
      }
      const double mx = sx / n, my = sy / n;
      const double cov = sxy - n * mx * my;
      const double ssx = std::max(sxx - n * mx * mx, 0.0);
      const double ssy = std::max(syy - n * my * my, 0.0);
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
      gr[k] = gk;
      vr[k] = vk;
    }
  }
}

/// refparams_vecgsm: covariance of all (overlapping) M x M blocks of the reference subband, its
/// eigenvalues, and the multiplier field s^2 = x' C^-1 x / M^2 on the non-overlapping blocks.
/// The sums run down the rows into per-column accumulators (vectorised), then across them.
INKLEARN_SIMD_CLONES
void reference_gsm(const cv::Mat& y, cv::Mat& ss, Vector9& lambda) {
  const int rows = y.rows - kM + 1, cols = y.cols - kM + 1;
  const double count = static_cast<double>(rows) * cols;
  // Component a = j * M + k holds the pixel at row offset k, column offset j of a block.
  auto offset = [](int a) { return std::pair<int, int>{a % kM, a / kM}; };
  constexpr int kPairs = kDim * (kDim + 1) / 2;
  thread_local std::vector<double> column_buffer, centred_buffer, product_buffer;
  // Means: per-column sums over the row range of each row offset, then across the columns.
  cv::Mat column_sums = plane(column_buffer, kM, y.cols);
  column_sums.setTo(0.0);
  for (int k = 0; k < kM; ++k) {
    double* acc = column_sums.ptr<double>(k);
    for (int r = k; r < k + rows; ++r) {
      const double* p = y.ptr<double>(r);
      for (int c = 0; c < y.cols; ++c) acc[c] += p[c];
    }
  }
  std::array<double, kDim> mean{};
  for (int a = 0; a < kDim; ++a) {
    const auto [k, j] = offset(a);
    const double* acc = column_sums.ptr<double>(k) + j;
    double s = 0.0;
    for (int c = 0; c < cols; ++c) s += acc[c];
    mean[static_cast<std::size_t>(a)] = s / count;
  }
  // Covariances: the centred components of one row of blocks, then every pair's products.
  cv::Mat centred = plane(centred_buffer, kDim, cols);
  cv::Mat products = plane(product_buffer, kPairs, cols);
  products.setTo(0.0);
  for (int r = 0; r < rows; ++r) {
    for (int a = 0; a < kDim; ++a) {
      const auto [k, j] = offset(a);
      const double* p = y.ptr<double>(r + k) + j;
      const double m = mean[static_cast<std::size_t>(a)];
      double* u = centred.ptr<double>(a);
      for (int c = 0; c < cols; ++c) u[c] = p[c] - m;
    }
    int pair = 0;
    for (int a = 0; a < kDim; ++a)
      for (int b = a; b < kDim; ++b, ++pair) {
        const double* ua = centred.ptr<double>(a);
        const double* ub = centred.ptr<double>(b);
        double* acc = products.ptr<double>(pair);
#pragma GCC ivdep
        for (int c = 0; c < cols; ++c) acc[c] += ua[c] * ub[c];
      }
  }
  Matrix9 cu;
  int pair = 0;
  for (int a = 0; a < kDim; ++a)
    for (int b = a; b < kDim; ++b, ++pair) {
      const double* acc = products.ptr<double>(pair);
      double s = 0.0;
      for (int c = 0; c < cols; ++c) s += acc[c];
      cu(a, b) = cu(b, a) = s / count;
    }
  const Matrix9 inv = cu.inverse();
  ss.create(y.rows / kM, y.cols / kM, CV_64F);
  for (int bi = 0; bi < ss.rows; ++bi) {
    double* out = ss.ptr<double>(bi);
    for (int bj = 0; bj < ss.cols; ++bj) {
      std::array<double, kDim> v;
      for (int a = 0; a < kDim; ++a) {
        const auto [k, j] = offset(a);
        v[static_cast<std::size_t>(a)] = y.at<double>(bi * kM + k, bj * kM + j);
      }
      double q = 0.0;
      for (int a = 0; a < kDim; ++a) {
        double row = 0.0;
        for (int b = 0; b < kDim; ++b) row += inv(a, b) * v[static_cast<std::size_t>(b)];
        q += v[static_cast<std::size_t>(a)] * row;
      }
      out[bj] = q / kDim;
    }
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
    if (s <= 4 || cropped <= (window_side(level) - 1) / 2 || cropped / kM - 2 * border_blocks(level) < 1) return false;
    s = (s + 1) / 2;
  }
  return true;
}

/// What VIF and IFC compute from the reference alone: its pyramid, and per subband the GSM
/// multiplier field on the valid blocks, the eigenvalues, and VIF's denominator.
struct Reference {
  cv::Mat image;  // a copy of the 8-bit reference
  std::vector<PyramidLevel> pyramid;
  std::vector<cv::Mat> ss;
  std::vector<Vector9> lambda;
  double information = 0.0;
};

/// The reference analysis of `ref_u8`; the last one is kept per thread and reused when the next
/// reference has the same size and pixels (a study's variants of one character compare their
/// renderings with one demonstration). A new analysis gets new matrices, so the statistics of a
/// pair made from the previous one stay valid.
const Reference& reference_analysis(const cv::Mat& ref_u8) {
  thread_local Reference r;
  if (same_pixels(r.image, ref_u8)) return r;
  r = Reference{};
  cv::Mat ref;
  ref_u8.convertTo(ref, CV_64F);
  steerable_pyramid_bands(ref, r.pyramid);
  for (const SubbandRef& sub : kSubbands) {
    const PyramidLevel& level = r.pyramid[static_cast<std::size_t>(sub.level - 1)];
    const cv::Mat& band = sub.band4 ? level.band4 : level.band1;
    cv::Mat ss;
    Vector9 lambda;
    detail::reference_gsm(band(cv::Rect(0, 0, band.cols / kM * kM, band.rows / kM * kM)), ss, lambda);
    const int off = border_blocks(sub.level);
    r.ss.push_back(ss(cv::Rect(off, off, ss.cols - 2 * off, ss.rows - 2 * off)));
    r.lambda.push_back(lambda);
  }
  // VIF's denominator.
  Log2Sum den;
  for (std::size_t i = 0; i < kSubbands.size(); ++i)
    for (int j = 0; j < kDim; ++j) {
      const double lambda = r.lambda[i](j);
      for (int row = 0; row < r.ss[i].rows; ++row)
        for (int c = 0; c < r.ss[i].cols; ++c) den.add(1.0 + r.ss[i].at<double>(row, c) * lambda / kSigmaN2);
    }
  r.information = den.total();
  ref_u8.copyTo(r.image);
  return r;
}

/// The subband statistics of a pair: the reference's analysis (reference_analysis), the
/// distorted image's pyramid and the channel estimates.
void analyse(const cv::Mat& ref_u8, const cv::Mat& dist_u8, Analysis& analysis) {
  const int min_side = information_fidelity_min_side();
  if (ref_u8.rows < min_side || ref_u8.cols < min_side)
    throw DataError("VIF/IFC need images of at least " + std::to_string(min_side) + "x" + std::to_string(min_side) +
                    " pixels (4 pyramid levels), got " + std::to_string(ref_u8.cols) + "x" +
                    std::to_string(ref_u8.rows));
  const Reference& reference = reference_analysis(ref_u8);
  thread_local cv::Mat dist;
  thread_local std::vector<PyramidLevel> pd;
  dist_u8.convertTo(dist, CV_64F);
  steerable_pyramid_bands(dist, pd);
  analysis.subbands.resize(kSubbands.size());
  for (std::size_t i = 0; i < kSubbands.size(); ++i) {
    const SubbandRef& sub = kSubbands[i];
    const PyramidLevel& lr = reference.pyramid[static_cast<std::size_t>(sub.level - 1)];
    const PyramidLevel& ld = pd[static_cast<std::size_t>(sub.level - 1)];
    const cv::Mat& band_r = sub.band4 ? lr.band4 : lr.band1;
    const cv::Mat& band_d = sub.band4 ? ld.band4 : ld.band1;
    const cv::Rect crop(0, 0, band_r.cols / kM * kM, band_r.rows / kM * kM);
    SubbandStats& s = analysis.subbands[i];
    cv::Mat g, vv;
    detail::estimate_channel(band_r(crop), band_d(crop), window_side(sub.level), g, vv);
    const int off = border_blocks(sub.level);
    const cv::Rect valid(off, off, g.cols - 2 * off, g.rows - 2 * off);
    s.g = g(valid);
    s.vv = vv(valid);
    s.ss = reference.ss[i];
    s.lambda = reference.lambda[i];
  }
  analysis.reference_information = reference.information;
}

enum class Fidelity { kVif, kIfc };

/// The statistics of (ref, dist), shared by VIF and IFC on the calling thread: the last pair
/// analysed is kept for the *other* metric only and dropped when it has used it. So VIF then
/// IFC (or IFC then VIF) on one pair analyse it once, while a metric evaluated again on the same
/// pair analyses it again (memory stays at one pair; repeated runs cost what one does).
const Analysis& shared_analysis(const cv::Mat& ref_u8, const cv::Mat& dist_u8, Fidelity metric) {
  CV_Assert(ref_u8.type() == CV_8U && dist_u8.type() == CV_8U && ref_u8.size() == dist_u8.size() &&
            ref_u8.isContinuous() && dist_u8.isContinuous());
  struct Entry {
    cv::Mat ref, dist;  // copies of the pair
    Fidelity computed_by = Fidelity::kVif;
    bool kept = false;
    Analysis stats;
  };
  thread_local Entry entry;
  if (entry.kept && entry.computed_by != metric && same_pixels(entry.ref, ref_u8) && same_pixels(entry.dist, dist_u8)) {
    entry.kept = false;
    return entry.stats;
  }
  entry.kept = false;
  analyse(ref_u8, dist_u8, entry.stats);
  ref_u8.copyTo(entry.ref);
  dist_u8.copyTo(entry.dist);
  entry.computed_by = metric;
  entry.kept = true;
  return entry.stats;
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
  const Analysis& analysis = shared_analysis(ref, dist, Fidelity::kVif);
  Log2Sum num;
  for (const SubbandStats& s : analysis.subbands)
    for (int j = 0; j < kDim; ++j) {
      const double lambda = s.lambda(j);
      for (int r = 0; r < s.g.rows; ++r)
        for (int c = 0; c < s.g.cols; ++c) {
          const double g = s.g.at<double>(r, c), ss = s.ss.at<double>(r, c);
          num.add(1.0 + g * g * ss * lambda / (s.vv.at<double>(r, c) + kSigmaN2));
        }
    }
  return num.total() / analysis.reference_information;
}

double ifc(const cv::Mat& ref, const cv::Mat& dist) {
  Log2Sum sum;
  for (const SubbandStats& s : shared_analysis(ref, dist, Fidelity::kIfc).subbands)
    for (int j = 0; j < kDim; ++j) {
      const double lambda = s.lambda(j);
      for (int r = 0; r < s.g.rows; ++r)
        for (int c = 0; c < s.g.cols; ++c) {
          const double g = s.g.at<double>(r, c);
          sum.add(1.0 + g * g * s.ss.at<double>(r, c) * lambda / (s.vv.at<double>(r, c) + kIfcFloor));
        }
    }
  return sum.total() / (static_cast<double>(ref.rows) * ref.cols);
}

}  // namespace inklearn::iqa
