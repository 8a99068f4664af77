// inklearn_png_check FILE WIDTH HEIGHT MIN_COLOURS: the end-to-end check of a figure. Exit 0 when
// FILE decodes as an image of WIDTH x HEIGHT pixels that shows data, not just axes: at least
// MIN_COLOURS distinct chromatic colours (max - min channel >= 24; the frame, grid and text are
// gray) each cover 50 pixels or more (so anti-aliasing seams do not count), and 1 % of the
// pixels or more are not white. Prints what it measured.
#include <algorithm>
#include <cstdio>
#include <exception>
#include <map>
#include <string>

#include <opencv2/imgcodecs.hpp>

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: inklearn_png_check FILE WIDTH HEIGHT MIN_COLOURS\n");
    return 2;
  }
  try {
    const std::string file = argv[1];
    const int width = std::stoi(argv[2]), height = std::stoi(argv[3]), min_colours = std::stoi(argv[4]);
    const cv::Mat img = cv::imread(file, cv::IMREAD_COLOR);
    if (img.empty()) {
      std::fprintf(stderr, "%s: not a decodable image\n", file.c_str());
      return 1;
    }
    std::map<unsigned, long> counts;
    long not_white = 0;
    for (int r = 0; r < img.rows; ++r)
      for (int c = 0; c < img.cols; ++c) {
        const cv::Vec3b p = img.at<cv::Vec3b>(r, c);
        not_white += p != cv::Vec3b(255, 255, 255);
        if (std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) >= 24)
          ++counts[(static_cast<unsigned>(p[2]) << 16) | (static_cast<unsigned>(p[1]) << 8) | p[0]];
      }
    int colours = 0;
    for (const auto& [colour, n] : counts) colours += n >= 50;
    const double share = 100.0 * static_cast<double>(not_white) / (static_cast<double>(img.total()));
    std::printf("%s: %d x %d, %d chromatic colours on >= 50 pixels, %.1f %% not white\n", file.c_str(), img.cols,
                img.rows, colours, share);
    if (img.cols != width || img.rows != height) {
      std::fprintf(stderr, "%s: %d x %d, expected %d x %d\n", file.c_str(), img.cols, img.rows, width, height);
      return 1;
    }
    if (colours < min_colours || share < 1.0) {
      std::fprintf(stderr, "%s: looks blank (%d colours, expected >= %d; %.1f %% not white)\n", file.c_str(), colours,
                   min_colours, share);
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "inklearn_png_check: %s\n", e.what());
    return 2;
  }
}
