#pragma once
// Reading images for the image-quality metrics (used by `inklearn compare` and `inklearn bench`):
// PNG, JPEG, BMP, TIFF or PBM/PGM/PPM read by OpenCV, converted to the 8-bit gray GrayImage every metric takes.
#include <cstdint>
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

/// Most pixels an input image may declare: 2^26 (e.g. 8192 x 8192). OpenCV would allocate up to
/// 2^30 pixels for a few bytes of header before finding out the file holds no such data.
inline constexpr std::uint64_t kMaxImagePixels = std::uint64_t{1} << 26;

/// Before any decoding: refuses a file of a format other than PNG, JPEG, BMP, TIFF (and BigTIFF)
/// and PBM/PGM/PPM (P1 to P6), told by its first bytes, and one whose header declares more than
/// kMaxImagePixels pixels (a TIFF's tiles too). OpenCV would allocate what a header declares, up
/// to 2^30 pixels, before finding out the file holds no such data (a 50-byte BMP declaring 22788 x
/// 41476 made it allocate 2.8 GB), and it decodes further formats (JPEG 2000, OpenEXR, WebP,
/// DICOM, ...) whose headers are not checked here. A file too short for its header is left to
/// OpenCV, which cannot read it either. `unreadable` starts the message for a file that is refused
/// as unreadable ("not a readable image"). \throws DataError naming `file`.
void check_image_header(const std::filesystem::path& file, const std::string& unreadable);

/// Reads `file` and converts it to 8-bit gray: 16-bit samples are divided by 257 (rounded),
/// colour is converted with ITU-R BT.601 weights (OpenCV's BGR2GRAY), an alpha channel is
/// composited over white paper. Each conversion adds a note.
/// \throws DataError naming `file`: missing, unreadable or corrupt, or a sample type other than
/// 8- or 16-bit unsigned (float images are refused rather than guessed at).
LoadedImage load_gray_image(const std::filesystem::path& file);

}  // namespace inklearn::host
