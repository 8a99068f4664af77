#include "io/image.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <system_error>

#include "io/codecs.hpp"
#include <opencv2/imgproc.hpp>

#include "inklearn/core/errors.hpp"

namespace inklearn::host {
namespace {

// Composites the colour channels of a BGRA or gray+alpha image over white (255).
cv::Mat over_white(const cv::Mat& colour, const cv::Mat& alpha) {
  cv::Mat c, a, out;
  colour.convertTo(c, CV_32F);
  alpha.convertTo(a, CV_32F, 1.0 / 255.0);
  if (c.channels() == 3) cv::cvtColor(a, a, cv::COLOR_GRAY2BGR);
  cv::Mat white(c.size(), c.type(), cv::Scalar::all(255.0));
  out = c.mul(a) + white.mul(cv::Scalar::all(1.0) - a);
  out.convertTo(out, CV_8U);  // rounds and saturates
  return out;
}

// The first bytes of a file and reads at any offset, for the header checks below.
class HeaderReader {
 public:
  explicit HeaderReader(const std::filesystem::path& file) : in_(file, std::ios::binary) {
    std::error_code ec;
    size_ = std::filesystem::file_size(file, ec);
    if (ec) size_ = 0;
  }
  std::uint64_t size() const { return size_; }
  /// Reads `n` bytes at `offset`; false when the file ends before.
  bool read(std::uint64_t offset, unsigned char* out, std::size_t n) {
    if (!in_ || offset > size_ || n > size_ - offset) return false;
    in_.seekg(static_cast<std::streamoff>(offset));
    return static_cast<bool>(in_.read(reinterpret_cast<char*>(out), static_cast<std::streamsize>(n)));
  }

 private:
  std::ifstream in_;
  std::uint64_t size_ = 0;
};

std::uint32_t big_endian(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) | std::uint32_t{p[3]};
}

std::uint64_t unsigned_le(const unsigned char* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

std::uint64_t unsigned_be(const unsigned char* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return v;
}

// The size a header declares; `found` false when the header is cut short or damaged in a way the
// decoder refuses too (OpenCV then fails to read the file, with the caller's message).
struct Declared {
  std::uint64_t width = 0, height = 0;
  bool found = false;
};

std::uint64_t magnitude32(std::uint64_t raw) {  // a 32-bit two's-complement field's absolute value
  const auto x = static_cast<std::int64_t>(static_cast<std::int32_t>(static_cast<std::uint32_t>(raw)));
  return static_cast<std::uint64_t>(x < 0 ? -x : x);
}

Declared bmp_size(HeaderReader& r) {
  unsigned char h[26];
  if (!r.read(0, h, sizeof h)) return {};
  if (unsigned_le(h + 14, 4) == 12) return {unsigned_le(h + 18, 2), unsigned_le(h + 20, 2), true};  // OS/2 1.x
  return {magnitude32(unsigned_le(h + 18, 4)), magnitude32(unsigned_le(h + 22, 4)), true};  // height < 0: top-down
}

// JPEG: the first SOFn segment, with markers found as libjpeg finds them (bytes that are not a
// marker are skipped, so are 0xFF fill bytes; 0xFF 0x00 is not a marker). Throws `damaged` when
// the search goes on too long to follow.
Declared jpeg_size(HeaderReader& r, const std::string& damaged) {
  std::uint64_t pos = 2;  // after SOI
  std::uint64_t skipped = 0;
  unsigned char b[7];
  for (int segments = 0; segments < 65536; ++segments) {
    unsigned char c = 0;
    for (;;) {
      if (!r.read(pos++, &c, 1)) return {};
      if (c != 0xFF) {
        if (++skipped > (1u << 16)) throw DataError(damaged + " (over 64 KiB of bytes outside its JPEG segments)");
        continue;
      }
      do {
        if (!r.read(pos++, &c, 1)) return {};
      } while (c == 0xFF);
      if (c != 0x00) break;
    }
    if ((c >= 0xD0 && c <= 0xD7) || c == 0x01) continue;  // standalone markers
    if (c == 0xD8 || c == 0xD9 || c == 0xDA) return {};   // SOI, EOI or SOS before a frame: libjpeg fails
    if (!r.read(pos, b, 2)) return {};
    const std::uint64_t length = unsigned_be(b, 2);
    if (c >= 0xC0 && c <= 0xCF && c != 0xC4 && c != 0xC8 && c != 0xCC) {  // SOF0 .. SOF15
      if (length < 8 || !r.read(pos + 2, b, 5)) return {};
      return {unsigned_be(b + 3, 2), unsigned_be(b + 1, 2), true};  // precision, height, width
    }
    if (length < 2) return {};
    pos += length;
  }
  throw DataError(damaged + " (over 65536 JPEG segments before its frame header)");
}

// TIFF and BigTIFF: ImageWidth and ImageLength and, when tiled, TileWidth and TileLength of the
// first directory (the one OpenCV reads; libtiff keeps the first of duplicated tags).
Declared tiff_size(HeaderReader& r, const unsigned char* head, Declared& tile, const std::string& damaged) {
  const bool le = head[0] == 'I';
  const auto num = [le](const unsigned char* p, int bytes) {
    return le ? unsigned_le(p, bytes) : unsigned_be(p, bytes);
  };
  const bool big = num(head + 2, 2) == 43;
  unsigned char b[20];
  std::uint64_t ifd = num(head + 4, 4);
  if (big) {
    if (!r.read(8, b, 8)) return {};
    ifd = num(b, 8);
  }
  const int count_bytes = big ? 8 : 2, entry_bytes = big ? 20 : 12, value_at = big ? 12 : 8;
  if (!r.read(ifd, b, static_cast<std::size_t>(count_bytes))) return {};
  const std::uint64_t entries = num(b, count_bytes);
  if (entries > 4096)
    throw DataError(damaged + " (its first TIFF directory has " + std::to_string(entries) + " entries)");
  Declared d;
  bool seen[4] = {false, false, false, false};
  std::uint64_t* const fields[4] = {&d.width, &d.height, &tile.width, &tile.height};
  for (std::uint64_t i = 0; i < entries; ++i) {
    if (!r.read(ifd + count_bytes + i * entry_bytes, b, static_cast<std::size_t>(entry_bytes))) return {};
    const std::uint64_t tag = num(b, 2), type = num(b + 2, 2);
    const int k = tag == 256 ? 0 : tag == 257 ? 1 : tag == 322 ? 2 : tag == 323 ? 3 : -1;
    if (k < 0 || seen[k]) continue;
    const unsigned char* v = b + value_at;
    std::uint64_t value = 0;
    if (type == 1 || type == 6)
      value = v[0];  // (S)BYTE
    else if (type == 3 || type == 8)
      value = num(v, 2);  // (S)SHORT
    else if (type == 4 || type == 9)
      value = num(v, 4);  // (S)LONG
    else if (big && (type == 16 || type == 17))
      value = num(v, 8);  // (S)LONG8
    else
      throw DataError(damaged + " (TIFF tag " + std::to_string(tag) + " of type " + std::to_string(type) + ")");
    *fields[k] = value;
    seen[k] = true;
  }
  tile.found = seen[2] || seen[3];
  d.found = seen[0] || seen[1];
  return d;
}

// PBM/PGM/PPM (P1 to P6): width and height in the text header.
Declared pnm_size(HeaderReader& r, bool& too_long) {
  unsigned char h[4096];
  const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(r.size(), sizeof h));
  if (!r.read(0, h, n)) return {};
  std::size_t i = 2;
  std::uint64_t values[2] = {0, 0};
  for (int v = 0; v < 2; ++v) {
    while (i < n && (std::isspace(h[i]) || h[i] == '#')) {
      if (h[i] == '#')
        while (i < n && h[i] != '\n' && h[i] != '\r') ++i;
      else
        ++i;
    }
    if (i == n) {
      too_long = n == sizeof h;
      return {};
    }
    if (!std::isdigit(h[i])) return {};
    while (i < n && std::isdigit(h[i]))
      values[v] = std::min<std::uint64_t>(values[v] * 10 + (h[i++] - '0'), 1ull << 40);
    if (i == n) {
      too_long = n == sizeof h;
      return {};
    }
  }
  return {values[0], values[1], true};
}

}  // namespace

void check_image_header(const std::filesystem::path& file, const std::string& unreadable) {
  HeaderReader r(file);
  const std::string damaged = file.string() + ": " + unreadable;
  unsigned char head[16] = {};
  if (!r.read(0, head, 8)) return;  // too short for any format: OpenCV cannot read it either
  static const unsigned char kPng[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  Declared d, tile;
  const char* format = "";
  if (std::memcmp(head, kPng, sizeof kPng) == 0) {
    // The IHDR chunk (length, "IHDR", width, height, ...) comes first.
    unsigned char ihdr[24];
    format = "PNG";
    if (r.read(0, ihdr, sizeof ihdr) && std::memcmp(ihdr + 12, "IHDR", 4) == 0)
      d = {big_endian(ihdr + 16), big_endian(ihdr + 20), true};
  } else if (head[0] == 0xFF && head[1] == 0xD8) {
    format = "JPEG";
    d = jpeg_size(r, damaged);
  } else if (head[0] == 'B' && head[1] == 'M') {
    format = "BMP";
    d = bmp_size(r);
  } else if ((std::memcmp(head, "II", 2) == 0 && (head[2] == 42 || head[2] == 43) && head[3] == 0) ||
             (std::memcmp(head, "MM", 2) == 0 && head[2] == 0 && (head[3] == 42 || head[3] == 43))) {
    format = "TIFF";
    d = tiff_size(r, head, tile, damaged);
  } else if (head[0] == 'P' && head[1] >= '1' && head[1] <= '6' && std::isspace(head[2])) {
    format = "PBM/PGM/PPM";
    bool too_long = false;
    d = pnm_size(r, too_long);
    if (too_long) throw DataError(damaged + " (its PBM/PGM/PPM header is longer than 4 KiB)");
  } else {
    throw DataError(damaged + " (not a PNG, JPEG, BMP, TIFF or PBM/PGM/PPM file; those are the formats read)");
  }
  for (const Declared* x : {&d, &tile})
    if (x->found && x->width != 0 && x->height > kMaxImagePixels / x->width)
      throw DataError(file.string() + ": the " + format + " header declares " + std::to_string(x->width) + " x " +
                      std::to_string(x->height) + " " + (x == &tile ? "pixels per tile" : "pixels") +
                      ", more than the " + std::to_string(kMaxImagePixels) + " (8192 x 8192) an input image may have");
}

LoadedImage load_gray_image(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw DataError(name + ": no such image file");
  check_image_header(file, "not a readable image");
  cv::Mat m;
  try {
    m = codecs::read(name, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    throw DataError(name + ": not a readable image (" + e.what() + ")");
  }
  if (m.empty()) throw DataError(name + ": not a readable image (corrupt, truncated or an unknown format)");
  LoadedImage out;
  if (m.depth() == CV_16U) {
    m.convertTo(m, CV_8U, 1.0 / 257.0);
    out.notes.push_back("16-bit samples converted to 8-bit (value / 257)");
  } else if (m.depth() != CV_8U) {
    throw DataError(name + ": unsupported sample type (only 8- and 16-bit unsigned images are read; convert it first)");
  }
  if (m.channels() == 2 || m.channels() == 4) {
    std::vector<cv::Mat> planes;
    cv::split(m, planes);
    const cv::Mat alpha = planes.back();
    planes.pop_back();
    cv::Mat colour;
    cv::merge(planes, colour);
    m = over_white(colour, alpha);
    out.notes.push_back("alpha channel composited over white");
  }
  if (m.channels() == 3) {
    cv::cvtColor(m, m, cv::COLOR_BGR2GRAY);
    out.notes.push_back("colour converted to gray (0.299 R + 0.587 G + 0.114 B)");
  }
  if (!m.isContinuous()) m = m.clone();
  out.image.width = m.cols;
  out.image.height = m.rows;
  out.image.pixels.assign(m.datastart, m.dataend);
  return out;
}

}  // namespace inklearn::host
