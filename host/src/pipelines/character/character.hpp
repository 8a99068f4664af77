#pragma once
// Internal to the character pipeline (src/pipelines/character*.cpp): from one static image of a
// character to a learnt writing skill, its reproduction and generalisation, and a simulated
// written image (the paper's Fig. 1; docs/character-pipeline.md). Per stroke, in writing order:
//   ink samples (stroke extractor) -> 2-D mixture fit -> axis coordinates -> time encoding
//   -> regression on t (gmr on a joint (t, u, v) mixture, or fgmr along the curved axes)
//   -> optional deviation analysis -> DMP learns the mean trajectory -> reproduction and a
//   generalisation (new size about a centre, new speed) -> renderer -> image metrics.
// learn_character() does the learning without touching the file system, so the benchmarks and the
// 60-character sweep (bench/pipeline) run exactly what `inklearn run` runs.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "inklearn/core/loader.hpp"
#include "inklearn/deviation/deviation.hpp"
#include "inklearn/host/config.hpp"
#include "inklearn/host/pipeline.hpp"
#include "inklearn/time_encoding/time_encoding.hpp"

namespace inklearn::host::character {

/// How many components each stroke's mixture gets (config "character.components").
struct ComponentRule {
  enum class Mode { kPlugin, kLength, kWidth, kResidual };
  Mode mode = Mode::kLength;
  double length_per_component = 20.0;  ///< kLength: px of median length per component
  double widths_per_component = 2.0;   ///< kWidth: component length in mean stroke widths
  double residual = 0.30;              ///< kResidual: RMS sample-to-axis distance / mean stroke width
  int min = 1;
  int max = 12;
};

/// The model the regressor conditions on t (config "character.regression.model").
enum class JointModel {
  kTimeline,    ///< inklearn::joint_time_mixture(spatial, timeline): what fgmr takes
  kPosterior,   ///< (t, u, v) moments under the spatial mixture's posteriors (+ EM iterations)
  kTimeSlices,  ///< (t, u, v) moments of K equal time slices (+ EM iterations), method.md §4.1
};

/// Executing the learnt writing with the optional executor (config "character.execution").
struct ExecutionOptions {
  PaperPlacement paper;               ///< where the canvas lies in the robot's world (m, rad)
  double speed = 0.03;                ///< m/s: one trajectory time unit (1 px of arc length) at this speed
  std::optional<double> brush_scale;  ///< ellipse factor of the widths; empty: the renderer's "scale" or 3
  bool generalised = true;            ///< execute the generalised writing too
};

/// Ground truth of the demonstration (config "data.ground_truth", docs/formats.md): a stroke
/// label image (0 = paper, k + 1 = stroke k of the writing order) and the true medians.
struct GroundTruth {
  std::filesystem::path labels;   ///< empty: none
  std::filesystem::path medians;  ///< empty: none
};

/// Everything the pipeline reads from a resolved config (docs/configs.md, "character").
struct Options {
  std::filesystem::path image;        ///< empty: rendered from the stroke data's outlines
  bool image_is_render = false;       ///< the image is the hanzi folder's render of the stroke data
  std::filesystem::path stroke_data;  ///< empty: none (e.g. the skeleton extractor)
  GroundTruth ground_truth;
  int render_size = 256;        ///< side of the image rendered from outlines (or the font)
  std::filesystem::path font;   ///< non-empty: the image is the character in this font
  std::uint64_t font_seed = 1;  ///< placement and size of the font rendering
  std::string label;            ///< the character or the image's file name, for titles

  ComponentRule components;
  TimeEncodingOptions time_encoding;
  bool deviation = true;
  DeviationOptions deviation_options;
  int min_stroke_samples = 8;

  std::optional<int> steps;  ///< regression query count per stroke; empty: from `step`
  double step = 0.5;         ///< time between regression queries (px of arc length)
  JointModel model = JointModel::kPosterior;
  int em_iterations = 0;
  double joint_reg = 1e-3;  ///< px^2 added to the diagonal of the joint (t, u, v) covariances

  double scale = 0.5;                     ///< generalisation: size factor k
  std::optional<Eigen::Vector2d> centre;  ///< empty: the image centre
  double time_scale = 1.0;

  ExecutionOptions execution;

  bool figures = true;
  bool stroke_files = true;  ///< outputs.strokes: strokes/NN/ (samples, fits, regression CSVs)
  bool images = true;        ///< outputs.images: demonstration, simulated and generalised PNGs
  int figure_width = 900;
  int figure_height = 800;
  std::uint64_t seed = 1;
};

/// Reads the options; resolves the data paths (hanzi_dir + character) and checks that the files
/// exist. The choice of joint model for "auto" needs the regressor's id.
/// \throws DataError (missing files, unknown character), ConfigError (inconsistent fields).
Options parse_options(const LoadedConfig& config, const std::string& regressor_id);

/// The input image as 8-bit gray, and what was done to make it so.
struct InputImage {
  GrayImage image;
  std::vector<std::string> notes;  ///< e.g. "colour image converted to gray"
};

/// Reads a PNG (or any format OpenCV reads): 8-bit gray as is; 16-bit scaled to 8 bits, colour
/// converted to gray (alpha composited over white paper), each with a note.
/// \throws DataError for a missing, unreadable or corrupt file, or an unsupported pixel type.
InputImage read_image(const std::filesystem::path& file);
/// Reads a stroke label image (one channel, 8 or 16 bits) of width x height as ints.
/// \throws DataError for a missing or unreadable file, another pixel type or another size.
/// `strokes` > 0: the character's stroke count (labels above it, and a label image of paper only,
/// are DataErrors).
std::vector<int> read_label_image(const std::filesystem::path& file, int width, int height, int strokes);
/// Renders the outlines of a hanzi-writer-data document at size x size (core's glyph rasteriser).
GrayImage render_outlines(const nlohmann::json& stroke_data, int size, const std::string& source);
/// Writes an 8-bit gray PNG. \throws DataError when it cannot be written.
void write_image(const GrayImage& image, const std::filesystem::path& file);
/// The image scaled by `k` about `centre` (sample frame: pixel (col, row) at (col, row)), on a
/// canvas of the same size, white outside; area-averaged (4 x 4 supersampling).
GrayImage scale_about(const GrayImage& image, const Eigen::Vector2d& centre, double k);
/// The box of the pixel centres (col, row) of the image's ink (darker than 128); empty when none.
Eigen::AlignedBox2d ink_box(const GrayImage& image);

/// One plugin slot as the pipeline creates it (fresh instances per stroke where state matters).
struct SlotPlugin {
  std::string id;
  nlohmann::json params;
};

/// The resolved slots and metric plugins of a run, and the registry that creates them.
struct Plugins {
  const PluginRegistry* registry = nullptr;
  SlotPlugin extractor, mixture, regressor, primitive, renderer;
  std::vector<SlotPlugin> metrics;
  std::optional<SlotPlugin> executor;  ///< the optional "executor" slot
  FitCache* fits = nullptr;            ///< stroke fits shared with other runs of a study, or none
};

/// Plugins from a run request (slots) and the config's "metrics" list ("all" = every loaded
/// metric plugin, sorted by id). \throws ConfigError for an unknown or mistyped metric id.
Plugins resolve_plugins(const LoadedConfig& config, const std::vector<ResolvedSlot>& slots,
                        const PluginRegistry& registry);

/// Seconds spent per stage, wall clock and CPU time of the running thread (docs/formats.md,
/// character summary): input, extraction, fit, time_encoding, regression, deviation, dmp,
/// rendering (learning = their sum), then metrics, figures, outputs and total.
struct StageTimes {
  std::map<std::string, double> wall, cpu;
};

/// Times consecutive stages: lap(stage) adds the time since the previous lap (or construction)
/// to `stage`.
class StageClock {
 public:
  explicit StageClock(StageTimes& into);
  void lap(const std::string& stage);
  /// Starts the next lap now (the time since the previous lap is not counted).
  void restart();

 private:
  StageTimes& into_;
  double wall_ = 0.0, cpu_ = 0.0;
};

/// Everything learnt for one stroke.
struct StrokeResult {
  int index = 0;  ///< 0-based index in the extractor's writing order
  Stroke stroke;
  FitResult fit;
  nlohmann::json fit_params;                     ///< the mixture params used (components set by the rule)
  std::vector<nlohmann::json> component_trials;  ///< kResidual: K tried and its residual
  TimeEncoding time;
  Mixture joint;          ///< the model the regressor conditioned on t
  Trajectory regression;  ///< regression output (mean, covariance per step)
  Trajectory learnt;      ///< after deviation analysis (= regression without DA)
  std::optional<DeviationResult> deviation;
  Trajectory reproduction;  ///< DMP rollout, learnt start and goal
  Trajectory generalised;   ///< DMP rollout at the new size and speed, covariances k^2 scaled
  nlohmann::json dmp_parameters;
  double length = 0.0;         ///< arc length of the learnt trajectory, px
  double dmp_max_error = 0.0;  ///< max distance of the reproduction from the learnt trajectory at equal times, px
  double dmp_end_error = 0.0;  ///< distance of the reproduction's last point from the learnt end point, px
  double generalised_start_error = 0.0;  ///< to the one-point-perspective start, px
  double generalised_end_error = 0.0;    ///< to the one-point-perspective end, px
  Eigen::Vector2d new_start = Eigen::Vector2d::Zero(), new_end = Eigen::Vector2d::Zero();
};

/// A stroke the pipeline left out, and why.
struct SkippedStroke {
  int index = 0;
  Eigen::Index samples = 0;
  std::string reason;
};

/// One execution of a writing by the executor plugin.
struct Execution {
  ExecutionResult run;
  double seconds_per_unit = 0.0;  ///< s per trajectory time unit
  double metres_per_px = 0.0;     ///< paper scale
};

/// The whole learnt character and its renderings.
struct CharacterResult {
  GrayImage demonstration;
  nlohmann::json stroke_data;  ///< the prior (hanzi-writer-data document), null when there is none
  std::vector<std::string> notes;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  std::vector<StrokeResult> strokes;
  std::vector<SkippedStroke> skipped;
  GrayImage simulated;                            ///< the learnt trajectories rendered on the demonstration's canvas
  GrayImage generalised;                          ///< the generalised character rendered on the same canvas
  GrayImage generalised_reference;                ///< the demonstration scaled by k about the centre
  double ink_iou = 0.0;                           ///< simulated vs demonstration (gray < 128)
  double generalised_ink_iou = 0.0;               ///< generalised vs generalised_reference
  std::optional<Execution> executed;              ///< the learnt writing done by the executor
  std::optional<Execution> executed_generalised;  ///< the generalised writing done by the executor
  std::size_t reused_fits = 0;  ///< stroke fits taken from an earlier run of the study (Plugins::fits)
  nlohmann::json extraction = nlohmann::json::object();  ///< the extractor's details (StrokeSet::details)
  /// The prior's medians (stroke data) placed on the image by the em box alone, sample frame: what
  /// a registering extractor starts from (figures/strokes.png). Empty without stroke data.
  std::vector<Eigen::MatrixXd> prior_medians;
  StageTimes seconds;
};

/// Reads the input (image, stroke data), extracts the strokes and learns every stroke; renders
/// the simulated and the generalised character. Reports progress through `ctx`.
/// \throws DataError / AlgorithmError / ConfigError; nothing is written.
CharacterResult learn_character(const Options& options, const Plugins& plugins, const RunContext& ctx);

/// Learns one stroke (fit, time encoding, regression, deviation analysis, DMP, generalisation).
StrokeResult learn_stroke(int index, const Stroke& stroke, const Options& options, const Plugins& plugins,
                          const Eigen::Vector2d& centre, const RunContext& ctx, StageTimes& seconds);

/// Fits the stroke's 2-D mixture with K from the component rule (docs/character-pipeline.md):
/// fills r.fit, r.fit_params and, for the residual rule, r.component_trials.
void fit_stroke_mixture(StrokeResult& r, const Options& options, const Plugins& plugins, const RunContext& ctx);

/// The joint (t, u, v) mixture of `model` from the spatial fit and the time encoding.
/// \throws AlgorithmError when no component keeps samples.
Mixture joint_model(JointModel model, const Eigen::MatrixXd& samples, const FitResult& fit, const TimeEncoding& time,
                    int em_iterations, double reg);

/// Compares the renderings with the demonstration: fills generalised_reference and the ink IoUs,
/// runs every metric plugin (reference = demonstration, test = simulated) and returns the
/// metrics.json document (docs/formats.md). A metric that cannot be computed on these images
/// (e.g. too small for VIF) is recorded as unavailable with the reason.
nlohmann::json evaluate(CharacterResult& result, const Options& options, const Plugins& plugins);

/// The stroke-level measures (metrics.json "strokes", docs/formats.md): stroke count against
/// the prior, order and direction against the reference medians (true medians, else the prior's),
/// distance to the extractor's median, turning per length, and with ground truth the share of
/// ink samples on the right stroke. \throws DataError for unreadable ground-truth files.
nlohmann::json stroke_measures(const CharacterResult& result, const Options& options);

/// Writes the images, metrics.json and the per-stroke files into `out` (docs/formats.md,
/// "character results"; everything but summary.json).
void write_outputs(const CharacterResult& result, const Options& options, const nlohmann::json& metrics,
                   const Plugins& plugins, ResultsDir& out);
/// Writes summary.json: input, variant, stroke counts, headline metrics and the stage times.
void write_summary(const CharacterResult& result, const Options& options, const Plugins& plugins,
                   const nlohmann::json& metrics, const LoadedConfig& config, ResultsDir& out);

/// Runs the executor (when the config has one) on the learnt and the generalised trajectories.
/// \throws DataError (unreachable placement, a trajectory off the paper), AlgorithmError.
void execute_character(CharacterResult& result, const Options& options, const Plugins& plugins, const RunContext& ctx);
/// metrics.json's "executed" block: every metric and the ink IoU of executed.png (and of the
/// executed generalisation), beside simulated.png's.
nlohmann::json evaluate_execution(const CharacterResult& result, const Plugins& plugins);
/// The metric plugins' entries for (reference, test) as in metrics.json "image".
nlohmann::json image_metrics(const Plugins& plugins, const GrayImage& reference, const GrayImage& test);
/// Writes executed*.png and executed/ (per-step CSVs, the press test, execution.json).
void write_execution(const CharacterResult& result, const Plugins& plugins, ResultsDir& out);
/// summary.json's "execution" block (null without an executor).
nlohmann::json execution_summary(const CharacterResult& result, const Plugins& plugins);
/// The executor figures: tip path coloured by pressure, joints against their limits.
void write_execution_figures(const CharacterResult& result, const Options& options, ResultsDir& out);

/// Writes the figures (paper Figs. 4, 6, 7 and the components figure) into `out/figures/`.
void write_figures(const CharacterResult& result, const Options& options, ResultsDir& out);

/// "01", "02", ...: the folder of stroke `index` (0-based) under strokes/.
std::string stroke_folder(int index);

}  // namespace inklearn::host::character
