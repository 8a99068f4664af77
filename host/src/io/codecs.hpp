#pragma once
// Reading, writing and encoding images with OpenCV's codecs, which live in libinklearn_codecs.so
// (host/codecs): the library is opened on the first call, so a command that touches no image
// (validate, plugins, bench status, a Slurm submission, ...) does not load the ≈ 120 shared
// libraries OpenCV's imgcodecs brings. Same arguments, results and exceptions as cv::imread,
// cv::imwrite and cv::imencode (the flags and parameters are imgcodecs' own constants).
#include <filesystem>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>
#include <opencv2/imgcodecs.hpp>  // the IMREAD_ and IMWRITE_ constants only; the functions are below

namespace inklearn::host::codecs {

/// cv::imread. \throws PluginLoadError when libinklearn_codecs.so cannot be opened.
cv::Mat read(const std::filesystem::path& file, int flags);
/// cv::imwrite.
bool write(const std::filesystem::path& file, const cv::Mat& image, const std::vector<int>& params = {});
/// cv::imencode.
bool encode(const std::string& ext, const cv::Mat& image, std::vector<unsigned char>& out,
            const std::vector<int>& params = {});

}  // namespace inklearn::host::codecs
