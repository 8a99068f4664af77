#pragma once
// Reading images for the image-quality metrics (used by `inklearn compare` and `inklearn bench`):
// any PNG/JPEG/... OpenCV reads, converted to the 8-bit gray GrayImage every metric takes.
#include <filesystem>
#include <string>
#include <vector>

#include "inklearn/core/types.hpp"

namespace inklearn::host {

/// An image read as 8-bit gray, with a note per conversion that was needed.
struct LoadedImage {
  GrayImage image;
  std::vector<std::string> notes;  ///< e.g. "16-bit gray converted to 8-bit (value / 257)"
};

/// Reads `file` and converts it to 8-bit gray: 16-bit samples are divided by 257 (rounded),
/// colour is converted with ITU-R BT.601 weights (OpenCV's BGR2GRAY), an alpha channel is
/// composited over white paper. Each conversion adds a note.
/// \throws DataError naming `file`: missing, unreadable or corrupt, or a sample type other than
/// 8- or 16-bit unsigned (float images are refused rather than guessed at).
LoadedImage load_gray_image(const std::filesystem::path& file);

}  // namespace inklearn::host
