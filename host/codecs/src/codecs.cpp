// libinklearn_codecs.so: OpenCV's image codecs for the host (io/codecs_abi.hpp). imgcodecs brings
// some 120 shared libraries with it (GDAL, GDCM, Poppler, OpenEXR, ...), whose loading was ≈ 60 ms
// of every start of the program; in a library of its own, only a process that reads or writes an
// image pays for it.
#include <opencv2/imgcodecs.hpp>

#include "io/codecs_abi.hpp"

namespace {

using inklearn::host::codecs::Table;

void read(const std::string& file, int flags, cv::Mat* out) { *out = cv::imread(file, flags); }

bool write(const std::string& file, const cv::Mat& image, const std::vector<int>& params) {
  return cv::imwrite(file, image, params);
}

bool encode(const std::string& ext, const cv::Mat& image, std::vector<unsigned char>* out,
            const std::vector<int>& params) {
  return cv::imencode(ext, image, *out, params);
}

const Table kTable{inklearn::host::codecs::kCodecsVersion, read, write, encode};

}  // namespace

extern "C" __attribute__((visibility("default"))) const Table* inklearn_codecs_table() { return &kTable; }
