/// \file skeleton.cpp
/// Plugin "skeleton": strokes from a character image alone (stroke data optional). Binarise (Otsu),
/// thin (Zhang-Suen or Guo-Hall, package thinning), build the skeleton graph and prune its spurs
/// (graph.hpp), join branches through junctions by direction continuity (join.hpp), order and
/// direct the strokes by the writing rules of method.md §1 (rules.hpp), and give each ink pixel to
/// the stroke nearest to it within the ink. A stroke's median is its skeleton chain, smoothed.
/// With stroke data (a prior), order and direction come from its medians instead (prior.hpp).
/// See README.md for the parameters and the measured accuracy.
#include <algorithm>
#include <cmath>
#include <deque>
#include <iterator>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "corners.hpp"
#include "graph.hpp"
#include "inklearn/core/errors.hpp"
#include "inklearn/core/kinds/stroke_extractor.hpp"
#include "inklearn/core/plugin.hpp"
#include "inklearn/thinning/thinning.hpp"
#include "join.hpp"
#include "prior.hpp"
#include "rules.hpp"

namespace inklearn::skeleton {
namespace {

constexpr ParamSpec kParams[] = {
    {"threshold", ParamType::kInteger, "\"auto\"", 1, 255, nullptr, true,
     "Ink is gray < threshold; \"auto\" takes Otsu's threshold of the image."},
    {"thinning", ParamType::kEnum, "\"zhang-suen\"", 0, 0, "zhang-suen|guo-hall", false,
     "Thinning algorithm (the same pixels as OpenCV ximgproc's)."},
    {"prune_length", ParamType::kNumber, "1.25", 0, 100, nullptr, false,
     "Spurs (junction-to-end branches) shorter than this many stroke widths are removed; the stroke "
     "width is estimated as twice the median distance from the skeleton to the paper."},
    {"short_branch", ParamType::kNumber, "2.5", 0, 100, nullptr, false,
     "Junction-to-end branches up to this many stroke widths long are a stroke's head or hook: after "
     "the straight joins they join what is left at a junction within short_join_angle, or as a hook."},
    {"short_join_angle", ParamType::kNumber, "65", 0, 180, nullptr, false,
     "Largest turn (degrees) for joining a head or hook branch."},
    {"join_angle", ParamType::kNumber, "35", 0, 180, nullptr, false,
     "Two branches meeting at a junction are one stroke when the path through the junction turns "
     "by at most this many degrees (the straightest pair is joined first)."},
    {"cross_join_angle", ParamType::kNumber, "60", 0, 180, nullptr, false,
     "At a junction of four or more branch ends, the two left after the other joins are one stroke "
     "(the second stroke of a crossing) when the path between them turns by at most this many degrees."},
    {"tangent_length", ParamType::kNumber, "8", 1, 1000, nullptr, false,
     "Pixels of a branch over which its direction at a junction is measured (after tangent_skip)."},
    {"tangent_skip", ParamType::kNumber, "0.5", 0, 10, nullptr, false,
     "Stroke widths of a branch next to a junction left out of its direction there (thinning bends "
     "the skeleton inside a junction)."},
    {"merge_junctions", ParamType::kNumber, "1.5", 0, 10, nullptr, false,
     "Junctions joined by a skeleton branch of at most this many stroke widths are one junction (a "
     "crossing thins to two T-junctions, farther apart the more oblique the crossing)."},
    {"split_corners", ParamType::kBoolean, "true", 0, 0, nullptr, false,
     "Split chains at sharp corners that no single stroke makes (any turn but right-then-down, "
     "down-then-right, down-left-then-right), e.g. around the frame of 口."},
    {"corner_angle", ParamType::kNumber, "50", 0, 180, nullptr, false,
     "A chain turning by more than this many degrees (measured over half a stroke width or more "
     "on each side) has a corner there."},
    {"min_stroke_length", ParamType::kInteger, "3", 1, 10000, nullptr, false,
     "Skeleton chains with fewer pixels are not strokes (their ink goes to the nearest stroke), "
     "unless no longer chain exists."},
    {"row_tolerance", ParamType::kNumber, "1.5", 0, 100, nullptr, false,
     "Stroke order: strokes whose bounding-box tops lie within this many stroke widths are ordered "
     "left to right, otherwise top to bottom."},
    {"order", ParamType::kEnum, "\"crossings\"", 0, 0, "crossings|bbox", false,
     "Stroke order: \"bbox\" sorts by the top, then the left, of each stroke's box (method.md §1); "
     "\"crossings\" also puts a horizontal stroke before a vertical one it crosses (横 before 竖)."},
    {"direction", ParamType::kEnum, "\"thickness\"", 0, 0, "thickness|dominant", false,
     "Stroke direction: \"dominant\" is method.md §1 (left to right when mostly horizontal, else top "
     "to bottom); \"thickness\" also starts a flat stroke rising to the right (提 or flat 撇) at "
     "its thicker end."},
    {"smooth", ParamType::kInteger, "2", 0, 100, nullptr, false,
     "Half-width (pixels) of the moving average that smooths the median (0: the raw chain)."},
    {"prior", ParamType::kEnum, "\"use\"", 0, 0, "use|ignore", false,
     "With stroke data (the character's hanzi-writer-data entry): \"use\" takes order and direction "
     "from its medians (fitted to the ink's bounding box, matched by DTW) and joins a leftover piece "
     "lying along a matched median to its stroke; \"ignore\" keeps the writing rules."},
    {"prior_join_gap", ParamType::kNumber, "2", 0, 100, nullptr, false,
     "With the prior: a leftover chain is joined to the stroke of the median it lies along when "
     "their ends are at most this many stroke widths apart."},
};

struct Settings {
  int threshold = 0;  // 0: Otsu
  thinning::Method thinning = thinning::Method::ZhangSuen;
  double prune_length = 1.25;  // stroke widths
  double short_branch = 2.5;   // stroke widths
  JoinOptions join;
  double tangent_skip = 0.5;     // stroke widths
  double merge_junctions = 1.5;  // stroke widths
  bool split_corners = true;
  CornerOptions corner;
  std::size_t min_stroke_length = 3;
  double row_tolerance = 1.5;  // stroke widths
  bool order_crossings = true;
  bool direction_thickness = true;
  int smooth = 2;
  bool use_prior = true;
  double prior_join_gap = 2.0;  // stroke widths
};

/// Ink mask (255 = ink) of the image.
cv::Mat binarise(const GrayImage& image, int threshold) {
  const cv::Mat gray(image.height, image.width, CV_8UC1, const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat ink;
  if (threshold > 0) {
    cv::threshold(gray, ink, threshold - 1, 255, cv::THRESH_BINARY_INV);  // gray <= t - 1
  } else {
    double min = 0, max = 0;
    cv::minMaxLoc(gray, &min, &max);
    if (min == max) return cv::Mat::zeros(gray.size(), CV_8UC1);  // one gray level: no ink
    cv::threshold(gray, ink, 0, 255, cv::THRESH_BINARY_INV | cv::THRESH_OTSU);
  }
  return ink;
}

/// The moving average of `chain` (half-width `half`, ends kept), as an M x 2 matrix, M >= 2.
Eigen::MatrixXd smooth_chain(const std::vector<cv::Point>& chain, int half) {
  const int n = static_cast<int>(chain.size());
  Eigen::MatrixXd m(std::max(n, 2), 2);
  for (int i = 0; i < n; ++i) {
    const int h = std::min({half, i, n - 1 - i});
    double u = 0, v = 0;
    for (int k = i - h; k <= i + h; ++k) {
      u += chain[static_cast<std::size_t>(k)].x;
      v += chain[static_cast<std::size_t>(k)].y;
    }
    m(i, 0) = u / (2 * h + 1);
    m(i, 1) = v / (2 * h + 1);
  }
  if (n == 1) m.row(1) = m.row(0);  // a one-pixel stroke: a median of zero length
  return m;
}

/// Breadth-first growth of `label` (8-neighbours) from every labelled pixel, into pixels where
/// `allowed` is non-zero (or everywhere when `allowed` is empty).
void grow(std::vector<int>& label, int w, int h, const cv::Mat& allowed) {
  std::deque<cv::Point> queue;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (label[static_cast<std::size_t>(y * w + x)] >= 0) queue.emplace_back(x, y);
  while (!queue.empty()) {
    const cv::Point p = queue.front();
    queue.pop_front();
    const int l = label[static_cast<std::size_t>(p.y * w + p.x)];
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const cv::Point q(p.x + dx, p.y + dy);
        if (q.x < 0 || q.y < 0 || q.x >= w || q.y >= h || (!allowed.empty() && !allowed.at<uchar>(q))) continue;
        int& lq = label[static_cast<std::size_t>(q.y * w + q.x)];
        if (lq < 0) {
          lq = l;
          queue.push_back(q);
        }
      }
  }
}

/// Stroke index of every pixel: for ink, the stroke whose skeleton is nearest along 8-connected
/// paths inside the ink (breadth-first from all skeletons at once); ink not connected to any
/// stroke (a dropped short chain) goes to the stroke nearest in chessboard distance.
std::vector<int> assign_pixels(const cv::Mat& ink, const std::vector<std::vector<cv::Point>>& chains) {
  const int w = ink.cols, h = ink.rows;
  std::vector<int> label(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), -1);
  for (std::size_t s = 0; s < chains.size(); ++s)
    for (const cv::Point& p : chains[s]) {
      int& l = label[static_cast<std::size_t>(p.y * w + p.x)];
      if (l < 0) l = static_cast<int>(s);
    }
  grow(label, w, h, ink);
  grow(label, w, h, cv::Mat());
  return label;
}

class Skeleton final : public StrokeExtractor {
 public:
  explicit Skeleton(const Settings& s) : s_(s) {}

 protected:
  StrokeSet do_extract(const StrokeInput& input, const RunContext& ctx) override {
    const GrayImage& image = input.image;
    const cv::Mat ink = binarise(image, s_.threshold);
    if (cv::countNonZero(ink) == 0) throw DataError(input.source + ": the image has no ink (a blank page?)");

    // Thin with a one-pixel paper border so that strokes touching the image edge thin properly.
    cv::Mat padded;
    cv::copyMakeBorder(ink, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
    thinning::thin(padded.data, padded.rows, padded.cols, static_cast<std::ptrdiff_t>(padded.step), s_.thinning);
    cv::Mat skeleton = padded(cv::Rect(1, 1, ink.cols, ink.rows)).clone();
    if (cv::countNonZero(skeleton) == 0) skeleton = ink.clone();  // Zhang-Suen can erase a 2x2 blob whole

    const cv::Mat thickness = paper_distance(ink);
    const double width = stroke_width(thickness, skeleton);
    const Graph graph = prune_spurs(skeleton, s_.prune_length * width);
    JoinOptions join = s_.join;
    join.skip = s_.tangent_skip * width;
    join.merge_length = s_.merge_junctions * width;
    join.short_branch = s_.short_branch * width;
    CornerOptions corner = s_.corner;
    corner.arm = std::max(corner.arm, width / 2);
    corner.min_piece = width;
    corner.max_hook = 3 * width;
    const std::vector<Chain> joined = join_branches(graph, join);
    std::vector<std::vector<cv::Point>> chains;
    if (s_.split_corners) {
      chains = split_at_corners(joined, corner);
    } else {
      for (const Chain& c : joined) chains.push_back(c.pixels);
    }
    drop_short(chains);

    for (auto& c : chains)
      if (should_reverse(c, s_.direction_thickness ? thickness : cv::Mat())) std::reverse(c.begin(), c.end());
    const std::vector<std::size_t> order = writing_order(chains, s_.row_tolerance * width, s_.order_crossings, width);
    std::vector<std::vector<cv::Point>> ordered;
    for (std::size_t i : order) ordered.push_back(std::move(chains[i]));
    const bool prior = s_.use_prior && !input.stroke_data.is_null();
    if (prior)
      ordered = order_by_prior(std::move(ordered), fit_prior_medians(input.stroke_data, ink, input.source),
                               s_.prior_join_gap * width);

    const std::vector<int> label = assign_pixels(ink, ordered);
    StrokeSet out{image.width, image.height, {}};
    std::vector<std::vector<cv::Point>> pixels(ordered.size());
    for (int y = 0; y < ink.rows; ++y)
      for (int x = 0; x < ink.cols; ++x) {
        const int l = label[static_cast<std::size_t>(y * ink.cols + x)];
        if (ink.at<uchar>(y, x) && l >= 0) pixels[static_cast<std::size_t>(l)].emplace_back(x, y);
      }
    for (std::size_t s = 0; s < ordered.size(); ++s) {
      if (pixels[s].empty()) continue;  // a chain whose every pixel an earlier stroke took
      Stroke st;
      st.samples.resize(static_cast<Eigen::Index>(pixels[s].size()), 2);
      for (std::size_t i = 0; i < pixels[s].size(); ++i) {
        st.samples(static_cast<Eigen::Index>(i), 0) = pixels[s][i].x;
        st.samples(static_cast<Eigen::Index>(i), 1) = pixels[s][i].y;
      }
      st.median = smooth_chain(ordered[s], s_.smooth);
      out.strokes.push_back(std::move(st));
    }
    ctx.report("skeleton", 1.0,
               std::to_string(out.strokes.size()) + " strokes, stroke width " + std::to_string(width) + " px, " +
                   std::to_string(graph.nodes.size()) + " graph nodes" +
                   (prior ? ", order and direction from the prior" : ""));
    return out;
  }

 private:
  /// Distance (px, CV_32F) from each ink pixel to the nearest paper pixel, the image edge counting
  /// as paper.
  static cv::Mat paper_distance(const cv::Mat& ink) {
    cv::Mat padded, dist;
    cv::copyMakeBorder(ink, padded, 1, 1, 1, 1, cv::BORDER_CONSTANT, 0);
    cv::distanceTransform(padded, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
    return dist(cv::Rect(1, 1, ink.cols, ink.rows)).clone();
  }

  /// Twice the median distance from a skeleton pixel to the paper (at least 1).
  static double stroke_width(const cv::Mat& thickness, const cv::Mat& skeleton) {
    std::vector<float> d;
    for (int y = 0; y < skeleton.rows; ++y)
      for (int x = 0; x < skeleton.cols; ++x)
        if (skeleton.at<uchar>(y, x)) d.push_back(thickness.at<float>(y, x));
    if (d.empty()) return 1.0;
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    return std::max(1.0, 2.0 * d[d.size() / 2]);
  }

  /// Drops chains shorter than min_stroke_length unless that would drop all of them.
  void drop_short(std::vector<std::vector<cv::Point>>& chains) const {
    std::vector<std::vector<cv::Point>> kept;
    for (auto& c : chains)
      if (c.size() >= s_.min_stroke_length) kept.push_back(c);
    if (!kept.empty()) {
      chains = std::move(kept);
      return;
    }
    if (chains.empty()) throw AlgorithmError("skeleton: the skeleton graph has no branch and no node");
    // Nothing long enough (a dot): keep the longest chain.
    auto longest = std::max_element(chains.begin(), chains.end(),
                                    [](const auto& a, const auto& b) { return a.size() < b.size(); });
    chains = {*longest};
  }

  Settings s_;
};

Plugin* create(const Params& p) {
  Settings s;
  s.threshold = p.is_auto("threshold") ? 0 : static_cast<int>(p.integer("threshold"));
  s.thinning = p.string("thinning") == "guo-hall" ? thinning::Method::GuoHall : thinning::Method::ZhangSuen;
  s.prune_length = p.number("prune_length");
  s.short_branch = p.number("short_branch");
  s.join.short_turn_deg = p.number("short_join_angle");
  s.join.cross_turn_deg = p.number("cross_join_angle");
  s.join.max_turn_deg = p.number("join_angle");
  s.join.span = p.number("tangent_length");
  s.tangent_skip = p.number("tangent_skip");
  s.merge_junctions = p.number("merge_junctions");
  s.split_corners = p.boolean("split_corners");
  s.corner.min_turn_deg = p.number("corner_angle");
  s.min_stroke_length = static_cast<std::size_t>(p.integer("min_stroke_length"));
  s.row_tolerance = p.number("row_tolerance");
  s.order_crossings = p.string("order") == "crossings";
  s.direction_thickness = p.string("direction") == "thickness";
  s.smooth = static_cast<int>(p.integer("smooth"));
  s.use_prior = p.string("prior") == "use";
  s.prior_join_gap = p.number("prior_join_gap");
  return new Skeleton(s);
}

const PluginDescriptor kDescriptor{
    kAbiVersion,
    PluginKind::kStrokeExtractor,
    "skeleton",
    "1.1.0",
    "Strokes from the image alone: thinning, skeleton graph, joins by direction, writing-rule order",
    INKLEARN_BUILD_ID,
    kParams,
    std::size(kParams),
    &create,
};

}  // namespace
}  // namespace inklearn::skeleton

INKLEARN_PLUGIN(inklearn::skeleton::kDescriptor)
