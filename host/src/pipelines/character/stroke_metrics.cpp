// Stroke-level measures of a character run (metrics.json "strokes", docs/formats.md): stroke
// count against the prior, order and direction of every learnt stroke against the reference
// medians, DTW / discrete Frechet distance to the extractor's median, smoothness (turning per
// length) of the learnt and DMP trajectories against the median's, and with ground truth the
// share of ink samples on the right stroke and the distance to the true medians.
#include <algorithm>
#include <cmath>
#include <utility>

#include "inklearn/core/errors.hpp"
#include "inklearn/core/json_schema.hpp"
#include "inklearn/glyph/glyph.hpp"
#include "inklearn/host/fit_cache.hpp"
#include "inklearn/stroke_measures/stroke_measures.hpp"
#include "pipelines/character/character.hpp"

namespace inklearn::host::character {
namespace {

namespace sm = stroke_measures;

constexpr double kDistanceSpacing = 1.0;  ///< px between resampled points for DTW / Frechet
constexpr double kMatchSpacing = 2.0;     ///< px, for the stroke-to-reference assignment

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

double median_of(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The reference medians in the sample frame and what they are.
struct Reference {
  std::vector<Eigen::MatrixXd> medians;
  std::string kind;  ///< "true medians", "prior", "prior, box-aligned to the ink"
};

// The prior's medians in the sample frame of a width x height image (EmTransform), and the
// bounding box of its outlines there; empty when the stroke data has no usable medians.
struct Prior {
  std::vector<Eigen::MatrixXd> medians;
  Eigen::AlignedBox2d outline_box;
};

Prior prior_of(const nlohmann::json& stroke_data, int width, int height) {
  Prior p;
  if (stroke_data.is_null()) return p;
  const glyph::PixelGlyph g = glyph::to_pixels(glyph::parse_glyph(stroke_data, "stroke data"), width, height);
  for (const auto& m : g.medians) p.medians.push_back(glyph::to_sample_frame(m));
  for (const auto& o : g.outlines) p.outline_box.extend(o.bounds);
  p.outline_box.translate(Eigen::Vector2d(-0.5, -0.5));
  return p;
}

// True medians: {"medians": [[[u, v], ...], ...]} in the image frame (docs/formats.md).
std::vector<Eigen::MatrixXd> read_true_medians(const std::filesystem::path& file) {
  const nlohmann::json doc = read_json_file(file.string());
  const std::string where = file.string() + ": ";
  if (!doc.is_object() || !doc.contains("medians") || !doc["medians"].is_array() || doc["medians"].empty())
    throw DataError(where + "a true-medians document needs a non-empty \"medians\" array");
  std::vector<Eigen::MatrixXd> out;
  for (std::size_t k = 0; k < doc["medians"].size(); ++k) {
    const nlohmann::json& m = doc["medians"][k];
    if (!m.is_array() || m.size() < 2)
      throw DataError(where + "median " + std::to_string(k + 1) + " has fewer than 2 points");
    Eigen::MatrixXd pts(static_cast<Eigen::Index>(m.size()), 2);
    for (std::size_t i = 0; i < m.size(); ++i) {
      if (!m[i].is_array() || m[i].size() != 2 || !m[i][0].is_number() || !m[i][1].is_number())
        throw DataError(where + "median " + std::to_string(k + 1) + ", point " + std::to_string(i + 1) +
                        " is not a pair of numbers");
      pts.row(static_cast<Eigen::Index>(i)) << m[i][0].get<double>(), m[i][1].get<double>();
    }
    out.push_back(glyph::to_sample_frame(pts));
  }
  return out;
}

Reference reference_of(const CharacterResult& r, const Options& o, const Prior& prior,
                       const std::vector<Eigen::MatrixXd>& true_medians) {
  if (!true_medians.empty()) return {true_medians, "true medians"};
  if (prior.medians.empty()) return {};
  if ((o.image.empty() && o.font.empty()) || o.image_is_render)
    return {prior.medians, "prior"};  // rendered from the prior
  const Eigen::AlignedBox2d ink = ink_box(r.demonstration);
  if (ink.isEmpty() || prior.outline_box.isEmpty()) return {prior.medians, "prior"};
  const sm::BoxMap map = sm::BoxMap::fit(prior.outline_box, ink);
  Reference ref{{}, "prior, box-aligned to the ink"};
  for (const auto& m : prior.medians) ref.medians.push_back(map.apply(m));
  return ref;
}

// The distances below are pure functions of polylines, and the calling thread's previous run
// often measured the same ones: a study runs GMM+DA right after GMM on one thread, and GMM+DA's
// deviation analysis changes the widths only, so its positions are GMM's. Each memo keeps the
// previous run's inputs and results and is used only for inputs of equal values (same_values:
// the distances depend on the coordinates' differences alone, so equal values give equal bits).
bool all_same_values(const std::vector<Eigen::MatrixXd>& a, const std::vector<Eigen::MatrixXd>& b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [](const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) { return same_values(x, y); });
}

// Learnt stroke i -> reference median (index) or -1, by the least DTW in either direction (each
// polyline resampled once).
std::vector<int> match_strokes(const CharacterResult& r, const std::vector<Eigen::MatrixXd>& refs) {
  std::vector<Eigen::MatrixXd> learnt;
  for (const auto& s : r.strokes) learnt.push_back(sm::resample(s.learnt.position, kMatchSpacing));
  struct Memo {
    std::vector<Eigen::MatrixXd> learnt, refs;
    Eigen::MatrixXd cost;
  };
  thread_local Memo last;
  if (!all_same_values(last.learnt, learnt) || !all_same_values(last.refs, refs)) {
    std::vector<Eigen::MatrixXd> forward, backward;
    for (const auto& m : refs) {
      forward.push_back(sm::resample(m, kMatchSpacing));
      backward.push_back(sm::resample(sm::reversed(m), kMatchSpacing));
    }
    Eigen::MatrixXd cost(static_cast<Eigen::Index>(learnt.size()), static_cast<Eigen::Index>(refs.size()));
    for (std::size_t i = 0; i < learnt.size(); ++i)
      for (std::size_t j = 0; j < refs.size(); ++j)
        cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
            std::min(sm::dtw_mean(learnt[i], forward[j]), sm::dtw_mean(learnt[i], backward[j]));
    last = {std::move(learnt), refs, std::move(cost)};
  }
  return sm::assign(last.cost);
}

// DTW and discrete Frechet distance of each learnt stroke to its median, both resampled, for the
// calling thread's runs: the previous run's pairs are looked up first (see same_values).
class MedianDistances {
 public:
  static MedianDistances& of_thread() {
    thread_local MedianDistances m;
    return m;
  }
  void next_run() {
    std::swap(previous_, current_);
    current_.clear();
  }
  std::pair<double, double> get(const Eigen::MatrixXd& l, const Eigen::MatrixXd& median) {
    const auto hit = std::find_if(previous_.begin(), previous_.end(),
                                  [&](const Entry& e) { return same_values(e.l, l) && same_values(e.median, median); });
    current_.push_back(
        hit != previous_.end() ? *hit : Entry{l, median, sm::dtw_mean(l, median), sm::discrete_frechet(l, median)});
    return {current_.back().dtw, current_.back().frechet};
  }

 private:
  struct Entry {
    Eigen::MatrixXd l, median;
    double dtw, frechet;
  };
  std::vector<Entry> previous_, current_;
};

struct Smoothness {
  double learnt = 0.0, dmp = 0.0, median = 0.0;  // rad per 100 px
};

double ratio(double a, double b) { return b > 0.0 ? a / b : std::nan(""); }

// Ground truth: ink samples on the right stroke (label = stroke position + 1), ink covered.
nlohmann::json ink_labels(const CharacterResult& r, const std::vector<int>& labels) {
  const int w = r.demonstration.width, h = r.demonstration.height;
  std::vector<char> covered(labels.size(), 0);
  long on_ink = 0, right = 0, ink = 0, hit = 0;
  for (const auto& s : r.strokes)
    for (Eigen::Index k = 0; k < s.stroke.samples.rows(); ++k) {
      const long c = std::lround(s.stroke.samples(k, 0)), row = std::lround(s.stroke.samples(k, 1));
      if (c < 0 || row < 0 || c >= w || row >= h) continue;
      const std::size_t at = static_cast<std::size_t>(row) * w + static_cast<std::size_t>(c);
      if (labels[at] == 0) continue;
      ++on_ink;
      right += labels[at] == s.index + 1;
      covered[at] = 1;
    }
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] > 0) ++ink, hit += covered[i];
  return {{"ink_samples", on_ink},
          {"on_right_stroke", on_ink ? number_or_null(static_cast<double>(right) / on_ink) : nullptr},
          {"ink_pixels", ink},
          {"ink_covered", ink ? number_or_null(static_cast<double>(hit) / ink) : nullptr}};
}

// What the per-stroke measures add up to over the character.
struct Tally {
  std::vector<double> dtws, true_dtws;
  double turn[3] = {0, 0, 0}, len[3] = {0, 0, 0};  // learnt, dmp, median: total turning and length
  int order_right = 0, direction_right = 0;
};

// Turning of the learnt, DMP and median trajectories of stroke s; adds their turning and length
// to the tally's totals.
Smoothness smoothness_of(const StrokeResult& s, Tally& t) {
  const Eigen::MatrixXd* polys[3] = {&s.learnt.position, &s.reproduction.position, &s.stroke.median};
  Smoothness out;
  double* rates[3] = {&out.learnt, &out.dmp, &out.median};
  for (int k = 0; k < 3; ++k) {
    *rates[k] = sm::turning_per_100px(*polys[k]);
    const double lk = sm::length(*polys[k]);
    t.turn[k] += *rates[k] * lk / 100.0;
    t.len[k] += lk;
  }
  return out;
}

// The measures of learnt stroke s (metrics.json "strokes.strokes[]"), `match` being the index of
// its reference median or -1; adds them to the tally.
nlohmann::json stroke_entry(const StrokeResult& s, int match, const Reference& ref,
                            const std::vector<Eigen::MatrixXd>& truth, Tally& t) {
  const Eigen::MatrixXd& l = s.learnt.position;
  const Smoothness sm_ = smoothness_of(s, t);
  const Eigen::MatrixXd l_fine = sm::resample(l, kDistanceSpacing),
                        median_fine = sm::resample(s.stroke.median, kDistanceSpacing);
  const auto [d, frechet] = MedianDistances::of_thread().get(l_fine, median_fine);
  t.dtws.push_back(d);
  nlohmann::json e = {{"stroke", s.index + 1},
                      {"median_dtw_px", d},
                      {"median_frechet_px", frechet},
                      {"turning",
                       {{"learnt", sm_.learnt},
                        {"dmp", sm_.dmp},
                        {"median", sm_.median},
                        {"learnt_ratio", number_or_null(ratio(sm_.learnt, sm_.median))},
                        {"dmp_ratio", number_or_null(ratio(sm_.dmp, sm_.median))}}},
                      {"reference_stroke", nullptr},
                      {"order_right", nullptr},
                      {"direction_right", nullptr},
                      {"reference_dtw_px", nullptr}};
  if (match >= 0) {
    const Eigen::MatrixXd& m = ref.medians[static_cast<std::size_t>(match)];
    const bool in_order = match == s.index, forward = sm::same_direction(l, m);
    t.order_right += in_order;
    t.direction_right += forward;
    e["reference_stroke"] = match + 1;
    e["order_right"] = in_order;
    e["direction_right"] = forward;
    // The reference is often the stroke's own median (a demonstration rendered from the prior).
    const bool own = same_values(m, s.stroke.median);
    e["reference_dtw_px"] = own ? d : sm::dtw_mean(l_fine, sm::resample(m, kDistanceSpacing));
  }
  if (!truth.empty()) {
    const bool has = static_cast<std::size_t>(s.index) < truth.size();
    const double td =
        has ? sm::dtw_mean(l_fine, sm::resample(truth[static_cast<std::size_t>(s.index)], kDistanceSpacing))
            : std::nan("");
    if (has) t.true_dtws.push_back(td);
    e["true_median_dtw_px"] = number_or_null(td);
  }
  return e;
}

// The character's measures over its strokes (without the ground truth), `per_stroke` holding
// each stroke's.
nlohmann::json character_entry(const CharacterResult& r, const Prior& prior, const Reference& ref, const Tally& t,
                               const nlohmann::json& per_stroke) {
  const auto n = static_cast<double>(r.strokes.size());
  const std::size_t extracted = r.strokes.size() + r.skipped.size();
  const bool have_ref = !ref.medians.empty();
  const double rate[3] = {ratio(100.0 * t.turn[0], t.len[0]), ratio(100.0 * t.turn[1], t.len[1]),
                          ratio(100.0 * t.turn[2], t.len[2])};
  return {{"reference", have_ref ? nlohmann::json(ref.kind) : nlohmann::json(nullptr)},
          {"prior_strokes", prior.medians.empty() ? nlohmann::json(nullptr) : nlohmann::json(prior.medians.size())},
          {"extracted", extracted},
          {"learnt", r.strokes.size()},
          {"count_right",
           prior.medians.empty() ? nlohmann::json(nullptr) : nlohmann::json(extracted == prior.medians.size())},
          {"order_right", have_ref ? number_or_null(t.order_right / n) : nullptr},
          {"direction_right", have_ref ? number_or_null(t.direction_right / n) : nullptr},
          {"median_dtw_px", number_or_null(median_of(t.dtws))},
          {"turning",
           {{"learnt", number_or_null(rate[0])},
            {"dmp", number_or_null(rate[1])},
            {"median", number_or_null(rate[2])},
            {"learnt_ratio", number_or_null(ratio(rate[0], rate[2]))},
            {"dmp_ratio", number_or_null(ratio(rate[1], rate[2]))}}},
          {"ground_truth", nullptr},
          {"strokes", per_stroke}};
}

}  // namespace

nlohmann::json stroke_measures(const CharacterResult& r, const Options& o) {
  const int w = r.demonstration.width, h = r.demonstration.height;
  const Prior prior = prior_of(r.stroke_data, w, h);
  const std::vector<Eigen::MatrixXd> truth =
      o.ground_truth.medians.empty() ? std::vector<Eigen::MatrixXd>{} : read_true_medians(o.ground_truth.medians);
  const Reference ref = reference_of(r, o, prior, truth);
  const std::vector<int> match =
      ref.medians.empty() ? std::vector<int>(r.strokes.size(), -1) : match_strokes(r, ref.medians);
  Tally t;
  MedianDistances::of_thread().next_run();
  nlohmann::json per_stroke = nlohmann::json::array();
  for (std::size_t i = 0; i < r.strokes.size(); ++i)
    per_stroke.push_back(stroke_entry(r.strokes[i], match[i], ref, truth, t));
  nlohmann::json out = character_entry(r, prior, ref, t, per_stroke);
  if (!o.ground_truth.labels.empty() || !truth.empty()) {
    nlohmann::json gt = {{"true_strokes", truth.empty() ? nlohmann::json(nullptr) : nlohmann::json(truth.size())},
                         {"true_median_dtw_px", number_or_null(median_of(t.true_dtws))}};
    if (!o.ground_truth.labels.empty()) {
      const int strokes = r.stroke_data.is_object() && r.stroke_data.contains("strokes")
                              ? static_cast<int>(r.stroke_data["strokes"].size())
                              : 0;
      gt.update(ink_labels(r, read_label_image(o.ground_truth.labels, w, h, strokes)));
    }
    out["ground_truth"] = gt;
  }
  return out;
}

}  // namespace inklearn::host::character
