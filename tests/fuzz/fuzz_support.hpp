#pragma once
// Helpers shared by the fuzz targets: the expected-error filter and a temporary input file for
// the readers that only take a path (matio, OpenCV's imread).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "inklearn/core/errors.hpp"

namespace inklearn::fuzz {

/// Runs `body`; the library's own error types (a clear message for a bad input) are the expected
/// outcome and are swallowed. Anything else escapes and aborts the fuzzer: a finding.
template <class F>
void expect_clean(F&& body) {
  try {
    body();
  } catch (const inklearn::Error&) {}
}

/// A file in the temporary folder holding the input, removed on destruction (one per process).
class TempInput {
 public:
  TempInput(const std::uint8_t* data, std::size_t size, const char* suffix) {
    path_ =
        std::filesystem::temp_directory_path() / ("inklearn-fuzz-" + std::to_string(::getpid()) + std::string(suffix));
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  ~TempInput() {
    std::error_code ec;
    std::filesystem::remove(path_, ec);
  }
  TempInput(const TempInput&) = delete;
  TempInput& operator=(const TempInput&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace inklearn::fuzz
