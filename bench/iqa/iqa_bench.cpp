// Times the metrics of the `iqa` plugin library on the 256x256 pairs of tests/data/iqa: one JSON
// line per metric and pair ({task: "iqa-metric", impl: id, pair, ...}), then one per pair for all
// eight metrics in a row ({task: "iqa-all", impl: "iqa", pair, ...}). OpenCV runs single-threaded.
//
//   iqa_bench [--reps N] [--plugin-dir DIR] [--data DIR]
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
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

}  // namespace

int main(int argc, char** argv) {
  int reps = 20;
  std::filesystem::path plugin_dir = INKLEARN_BENCH_PLUGIN_DIR, data = INKLEARN_BENCH_DATA_DIR;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--reps") reps = std::atoi(argv[i + 1]);
    else if (flag == "--plugin-dir") plugin_dir = argv[i + 1];
    else if (flag == "--data") data = argv[i + 1];
    else {
      std::fprintf(stderr, "usage: iqa_bench [--reps N] [--plugin-dir DIR] [--data DIR]\n");
      return 2;
    }
  }
  cv::setNumThreads(1);
  inklearn::PluginRegistry registry;
  registry.load_file(plugin_dir / "inklearn_plugin_iqa.so");
  const std::vector<std::string> ids = {"psnr", "mse", "ssim", "fsim", "vsi", "vif", "ifc", "voi"};
  std::vector<std::shared_ptr<inklearn::Metric>> metrics;
  for (const auto& id : ids) metrics.push_back(registry.create_as<inklearn::Metric>(id, nullptr));

  const inklearn::GrayImage ref = read_gray(data / "ref_water.png");
  for (const std::string pair : {"blur", "noise", "shift3", "thick"}) {
    const inklearn::GrayImage dist = read_gray(data / ("dist_" + pair + ".png"));
    const nlohmann::json size = {ref.width, ref.height};
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const auto t = inklearn::bench::time_it([&] { metrics[k]->evaluate(ref, dist); }, reps);
      inklearn::bench::emit({{"task", "iqa-metric"}, {"impl", ids[k]}, {"pair", pair}, {"size", size}}, t);
    }
    const auto all = inklearn::bench::time_it(
        [&] {
          for (const auto& m : metrics) m->evaluate(ref, dist);
        },
        reps);
    inklearn::bench::emit({{"task", "iqa-all"}, {"impl", "iqa"}, {"pair", pair}, {"size", size}}, all);
  }
  return 0;
}
