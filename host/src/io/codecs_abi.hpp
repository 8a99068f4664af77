#pragma once
// What libinklearn_codecs.so (host/codecs) gives the host: OpenCV's imread, imwrite and imencode
// behind one table of functions, looked up by name when the host first reads or writes an image
// (io/codecs.hpp). Both sides are built from this header in one build; kCodecsVersion catches a
// library left over from another build.
#include <string>
#include <vector>

namespace cv {
class Mat;
}

namespace inklearn::host::codecs {

inline constexpr int kCodecsVersion = 1;

struct Table {
  int version;
  /// cv::imread(file, flags) into *out.
  void (*read)(const std::string& file, int flags, cv::Mat* out);
  /// cv::imwrite(file, image, params).
  bool (*write)(const std::string& file, const cv::Mat& image, const std::vector<int>& params);
  /// cv::imencode(ext, image, *out, params).
  bool (*encode)(const std::string& ext, const cv::Mat& image, std::vector<unsigned char>* out,
                 const std::vector<int>& params);
};

/// The name of the table's accessor, `const Table* inklearn_codecs_table()`, in the library.
inline constexpr const char* kTableSymbol = "inklearn_codecs_table";
inline constexpr const char* kLibraryName = "libinklearn_codecs.so";

}  // namespace inklearn::host::codecs
