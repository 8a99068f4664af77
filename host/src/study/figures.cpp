// Box plots and the demonstration/result grid of a study (see figures.hpp).
#include "study/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "io/codecs.hpp"
#include <opencv2/imgproc.hpp>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/compare.hpp"
#include "inklearn/host/csv.hpp"
#include "inklearn/host/plot.hpp"
#include "inklearn/host/study_stats.hpp"

namespace inklearn::host::study {
namespace {

namespace fs = std::filesystem;

Eigen::MatrixXd segment(double x0, double y0, double x1, double y1) {
  Eigen::MatrixXd m(2, 2);
  m << x0, y0, x1, y1;
  return m;
}

// One box per variant: quartile box, median bar, whiskers to the furthest values within 1.5 IQR
// of the box, and the values beyond them as points. Infinite values are left out.
void box_plot(const Plan& plan, const Results& r, std::size_t m, const fs::path& file) {
  const MetricSpec& spec = plan.metrics[m];
  plot::Figure fig(std::max(640, 200 + 140 * static_cast<int>(plan.variants.size())), 520);
  fig.set_title(spec.name + " (" + direction_name(spec.direction) + " is better), " + std::to_string(r.units) +
                " units");
  fig.set_labels("variant (1 = " + plan.variants.front().name + ", see legend)", spec.name);
  bool any = false;
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {
    std::vector<double> vals;
    for (double x : r.values[m][v])
      if (std::isfinite(x)) vals.push_back(x);
    if (vals.empty()) continue;
    any = true;
    std::sort(vals.begin(), vals.end());
    const Describe d = describe(vals);
    const double x = static_cast<double>(v + 1), w = 0.3;
    const plot::Color c = plot::palette(static_cast<int>(v));
    fig.add_band(segment(x - w, d.q1, x + w, d.q1), segment(x - w, d.q3, x + w, d.q3), c, 0.35, plan.variants[v].name);
    fig.add_line(segment(x - w, d.median, x + w, d.median), c, 3.0, "");
    const double lo_fence = d.q1 - 1.5 * d.iqr(), hi_fence = d.q3 + 1.5 * d.iqr();
    const double lo = *std::find_if(vals.begin(), vals.end(), [&](double y) { return y >= lo_fence; });
    const double hi = *std::find_if(vals.rbegin(), vals.rend(), [&](double y) { return y <= hi_fence; });
    fig.add_line(segment(x, d.q1, x, lo), c, 1.5, "");
    fig.add_line(segment(x, d.q3, x, hi), c, 1.5, "");
    fig.add_line(segment(x - w / 2, lo, x + w / 2, lo), c, 1.5, "");
    fig.add_line(segment(x - w / 2, hi, x + w / 2, hi), c, 1.5, "");
    for (double y : vals)
      if (y < lo || y > hi) fig.add_point(Eigen::Vector2d(x, y), c, 3.0, "");
  }
  if (!any) return;
  fig.save_png(file);
}

constexpr int kCell = 200, kHead = 28, kSide = 90;

// `image` scaled into a kCell x kCell cell (aspect kept), or the note when there is none.
void put_cell(cv::Mat& canvas, int row, int col, const fs::path& image, const std::string& note, int left = kSide) {
  const cv::Rect cell(left + col * kCell, kHead + row * kCell, kCell, kCell);
  cv::rectangle(canvas, cell, cv::Scalar(200, 200, 200), 1);
  cv::Mat im = image.empty() ? cv::Mat() : codecs::read(image.string(), cv::IMREAD_COLOR);
  if (im.empty()) {
    cv::putText(canvas, note, {cell.x + 10, cell.y + kCell / 2}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 160),
                1, cv::LINE_AA);
    return;
  }
  const double scale = std::min((kCell - 8.0) / im.cols, (kCell - 8.0) / im.rows);
  cv::Mat small;
  cv::resize(im, small,
             cv::Size(std::max(1, static_cast<int>(im.cols * scale)), std::max(1, static_cast<int>(im.rows * scale))),
             0, 0, cv::INTER_AREA);
  small.copyTo(
      canvas(cv::Rect(cell.x + (kCell - small.cols) / 2, cell.y + (kCell - small.rows) / 2, small.cols, small.rows)));
}

void label(cv::Mat& canvas, const std::string& text, cv::Point at) {
  cv::putText(canvas, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

// Rows: the grid items (first seed); columns: the demonstration (when the pipeline has one),
// then each variant's result.
void grid(const Plan& plan, const Results& r, const fs::path& out_dir, const fs::path& file) {
  if (plan.grid_items.empty()) return;
  const bool demo_column = plan.adapter->gives_images();
  const int cols = static_cast<int>(plan.variants.size()) + (demo_column ? 1 : 0);
  cv::Mat canvas(kHead + kCell * static_cast<int>(plan.grid_items.size()), kSide + kCell * cols, CV_8UC3,
                 cv::Scalar(255, 255, 255));
  if (demo_column) label(canvas, "demonstration", {kSide + 8, kHead - 9});
  for (std::size_t v = 0; v < plan.variants.size(); ++v)
    label(canvas, plan.variants[v].name,
          {kSide + (static_cast<int>(v) + (demo_column ? 1 : 0)) * kCell + 8, kHead - 9});
  for (std::size_t g = 0; g < plan.grid_items.size(); ++g) {
    const std::size_t item = plan.grid_items[g];
    const std::size_t unit = item * plan.seeds.size();
    const int row = static_cast<int>(g);
    label(canvas, plan.items[item].key, {6, kHead + row * kCell + kCell / 2});
    for (std::size_t v = 0; v < plan.variants.size(); ++v) {
      const nlohmann::json* run = r.rows[v][unit];
      const int col = static_cast<int>(v) + (demo_column ? 1 : 0);
      if (run == nullptr || (*run)["status"] != "ok") {
        put_cell(canvas, row, col, {}, run == nullptr ? "not run" : "failed");
        continue;
      }
      const RunReport report =
          plan.adapter->read_report(out_dir / (*run)["run_dir"].get<std::string>(), plan.items[item]);
      if (demo_column && v == 0) put_cell(canvas, row, 0, report.demonstration, "no image");
      put_cell(canvas, row, col, report.result, "no image");
    }
  }
  if (!codecs::write(file.string(), canvas)) throw DataError(file.string() + ": cannot write the figure");
}

// The strokes of a character run (strokes/NN/samples.csv: u, v, ...), each in its palette colour,
// on a white canvas the size of the demonstration.
fs::path draw_strokes(const fs::path& run_dir, const fs::path& demonstration, const fs::path& file) {
  const cv::Mat demo = codecs::read(demonstration.string(), cv::IMREAD_GRAYSCALE);
  if (demo.empty()) return {};
  cv::Mat canvas(demo.size(), CV_8UC3, cv::Scalar(255, 255, 255));
  for (int k = 1;; ++k) {
    char folder[16];
    std::snprintf(folder, sizeof folder, "%02d", k);
    const fs::path samples = run_dir / "strokes" / folder / "samples.csv";
    if (!fs::exists(samples)) break;
    const Eigen::MatrixXd uv = read_points_csv(samples);
    const plot::Color c = plot::palette(k - 1);
    for (Eigen::Index i = 0; i < uv.rows(); ++i) {
      const int col = static_cast<int>(std::lround(uv(i, 0))), row = static_cast<int>(std::lround(uv(i, 1)));
      if (col >= 0 && row >= 0 && col < canvas.cols && row < canvas.rows)
        canvas.at<cv::Vec3b>(row, col) = cv::Vec3b(c.b, c.g, c.r);
    }
  }
  if (!codecs::write(file.string(), canvas)) throw DataError(file.string() + ": cannot write the figure");
  return file;
}

// The paper's Fig. 5 for the panel item (first seed): demonstration, strokes, the components of
// each variant with a mixture plugin not shown yet, and every variant's simulated writing.
void panel(const Plan& plan, const Results& r, const fs::path& out_dir, const fs::path& file) {
  if (!plan.panel_item) return;
  const std::size_t item = *plan.panel_item, unit = item * plan.seeds.size();
  struct Cell {
    std::string title;
    fs::path image;
    std::string note;
  };
  std::vector<Cell> cells, simulated;
  std::vector<std::string> mixtures;
  for (std::size_t v = 0; v < plan.variants.size(); ++v) {
    const nlohmann::json* run = r.rows[v][unit];
    const std::string& name = plan.variants[v].name;
    if (run == nullptr || (*run)["status"] != "ok") {
      simulated.push_back({name, {}, run == nullptr ? "not run" : "failed"});
      continue;
    }
    const fs::path dir = out_dir / (*run)["run_dir"].get<std::string>();
    const RunReport report = plan.adapter->read_report(dir, plan.items[item]);
    if (cells.empty()) {
      cells.push_back({"demonstration", report.demonstration, "no image"});
      cells.push_back({"strokes", draw_strokes(dir, report.demonstration, out_dir / "figures" / "panel_strokes.png"),
                       "no strokes"});
    }
    const std::string mixture =
        plan.runs[item][v].config.resolved.value("mixture", nlohmann::json::object()).value("plugin", "");
    if (std::find(mixtures.begin(), mixtures.end(), mixture) == mixtures.end()) {
      mixtures.push_back(mixture);
      cells.push_back({mixture + " components", dir / "figures" / "components.png", "no figure"});
    }
    simulated.push_back({name, report.result, "no image"});
  }
  cells.insert(cells.end(), simulated.begin(), simulated.end());
  cv::Mat canvas(kHead + kCell, kCell * static_cast<int>(cells.size()), CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const int col = static_cast<int>(c);
    label(canvas, cells[c].title, {col * kCell + 8, kHead - 9});
    put_cell(canvas, 0, col, cells[c].image, cells[c].note, 0);
  }
  if (!codecs::write(file.string(), canvas)) throw DataError(file.string() + ": cannot write the figure");
}

}  // namespace

void write_figures(const Plan& plan, const Results& results, const fs::path& out_dir) {
  const fs::path dir = out_dir / "figures";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw DataError(dir.string() + ": cannot create the folder (" + ec.message() + ")");
  if (plan.study.at("figures").at("box_plots").get<bool>())
    for (std::size_t m = 0; m < plan.metrics.size(); ++m)
      box_plot(plan, results, m, dir / ("box_" + plan.metrics[m].id + ".png"));
  grid(plan, results, out_dir, dir / "grid.png");
  panel(plan, results, out_dir, dir / "panel.png");
}

}  // namespace inklearn::host::study
