// Times the metrics of the `iqa` plugin library on the 256x256 pairs of tests/data/iqa: one JSON
// line per metric and pair ({task: "iqa-metric", impl: id, pair, ...}), then one per pair for all
// eight metrics in a row ({task: "iqa-all", impl: "iqa", pair, ...}). OpenCV runs single-threaded.
// Besides the wall-clock fields of bench_util, "cpu_mean_s" is the thread CPU time per run (less
// sensitive to other processes sharing the core); the metric lines also give the "value" computed.
//
//   iqa_bench [--reps N] [--plugin-dir DIR] [--data DIR] [--metrics ID,ID,...]
//
// --metrics times only the listed metrics (default: all eight), and the "iqa" line those in a row,
// e.g. to profile one of them.
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/bench_util.hpp"
#include "inklearn/core/loader.hpp"

namespace {

inklearn::GrayImage read_gray(const std::filesystem::path& file) {
  const cv::Mat m = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  if (m.empty()) {
    std::fprintf(stderr, "iqa_bench: cannot read %s\n", file.c_str());
    std::exit(1);
  }
  inklearn::GrayImage im;
  im.width = m.cols;
  im.height = m.rows;
  im.pixels.assign(m.datastart, m.dataend);
  return im;
}

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// Times `body` with bench_util and prints its line with the mean thread CPU time per run added.
template <class F>
void measure(nlohmann::json fields, F&& body, int reps) {
  const double cpu0 = thread_cpu_seconds();
  const auto t = inklearn::bench::time_it(body, reps);
  fields["cpu_mean_s"] = (thread_cpu_seconds() - cpu0) / (reps + 1);  // time_it adds one warm-up run
  inklearn::bench::emit(std::move(fields), t);
}

}  // namespace

int main(int argc, char** argv) {
  int reps = 20;
  std::filesystem::path plugin_dir = INKLEARN_BENCH_PLUGIN_DIR, data = INKLEARN_BENCH_DATA_DIR;
  std::vector<std::string> ids = {"psnr", "mse", "ssim", "fsim", "vsi", "vif", "ifc", "voi"};
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--reps")
      reps = std::atoi(argv[i + 1]);
    else if (flag == "--plugin-dir")
      plugin_dir = argv[i + 1];
    else if (flag == "--data")
      data = argv[i + 1];
    else if (flag == "--metrics") {
      ids.clear();
      std::stringstream list(argv[i + 1]);
      for (std::string id; std::getline(list, id, ',');) ids.push_back(id);
    } else {
      std::fprintf(stderr, "usage: iqa_bench [--reps N] [--plugin-dir DIR] [--data DIR] [--metrics ID,ID,...]\n");
      return 2;
    }
  }
  cv::setNumThreads(1);
  inklearn::PluginRegistry registry;
  registry.load_file(plugin_dir / "inklearn_plugin_iqa.so");
  std::vector<std::shared_ptr<inklearn::Metric>> metrics;
  for (const auto& id : ids) metrics.push_back(registry.create_as<inklearn::Metric>(id, nullptr));

  const inklearn::GrayImage ref = read_gray(data / "ref_water.png");
  for (const std::string pair : {"blur", "noise", "shift3", "thick"}) {
    const inklearn::GrayImage dist = read_gray(data / ("dist_" + pair + ".png"));
    const nlohmann::json size = {ref.width, ref.height};
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const inklearn::MetricValue v = metrics[k]->evaluate(ref, dist);
      measure(
          {{"task", "iqa-metric"}, {"impl", ids[k]}, {"pair", pair}, {"size", size}, {"value", v.value}},
          [&] { metrics[k]->evaluate(ref, dist); }, reps);
    }
    measure(
        {{"task", "iqa-all"}, {"impl", "iqa"}, {"pair", pair}, {"size", size}},
        [&] {
          for (const auto& m : metrics) m->evaluate(ref, dist);
        },
        reps);
  }
  return 0;
}
