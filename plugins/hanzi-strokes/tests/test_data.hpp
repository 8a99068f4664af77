#pragma once
// Reading the committed test characters (tests/data/hanzi) for the hanzi-strokes tests.
#include <fstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "inklearn/core/types.hpp"

namespace hanzi_test {

inline std::string data_path(const std::string& name) {
  return std::string(INKLEARN_SOURCE_DIR) + "/tests/data/hanzi/" + name;
}

/// An 8-bit grayscale PNG as a GrayImage.
inline inklearn::GrayImage load_png(const std::string& name) {
  const cv::Mat m = cv::imread(data_path(name), cv::IMREAD_UNCHANGED);
  if (m.empty() || m.type() != CV_8UC1) throw std::runtime_error(name + ": not an 8-bit grayscale PNG");
  inklearn::GrayImage g{m.cols, m.rows, {}};
  g.pixels.assign(m.datastart, m.dataend);
  return g;
}

inline nlohmann::json load_json(const std::string& name) {
  std::ifstream in(data_path(name));
  return nlohmann::json::parse(in);
}

}  // namespace hanzi_test
