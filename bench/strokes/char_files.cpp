#include "char_files.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdio>

namespace inklearn::bench {
namespace {

// The code point of a string holding exactly one UTF-8 encoded character, or 0.
std::uint32_t single_code_point(const std::string& s) {
  if (s.empty()) return 0;
  const auto b0 = static_cast<unsigned char>(s[0]);
  const std::size_t len = b0 < 0x80 ? 1 : (b0 >> 5) == 0x6 ? 2 : (b0 >> 4) == 0xe ? 3 : (b0 >> 3) == 0x1e ? 4 : 0;
  if (len == 0 || s.size() != len) return 0;
  std::uint32_t cp = len == 1 ? b0 : b0 & (0x7f >> len);
  for (std::size_t i = 1; i < len; ++i) {
    const auto b = static_cast<unsigned char>(s[i]);
    if ((b >> 6) != 0x2) return 0;
    cp = (cp << 6) | (b & 0x3f);
  }
  return cp;
}

bool is_hex(const std::string& s) {
  return s.size() >= 4 && s.size() <= 6 &&
         std::all_of(s.begin(), s.end(), [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
}

}  // namespace

std::vector<CharFile> list_characters(const std::filesystem::path& dir) {
  std::vector<CharFile> out;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".json") continue;
    const std::string stem = entry.path().stem().string();
    if (is_hex(stem)) {
      out.push_back({entry.path(), stem});
    } else if (const std::uint32_t cp = single_code_point(stem); cp != 0) {
      char hex[16];
      std::snprintf(hex, sizeof hex, "%x", static_cast<unsigned>(cp));
      out.push_back({entry.path(), hex});
    }
  }
  std::sort(out.begin(), out.end(), [](const CharFile& a, const CharFile& b) {
    return std::stoul(a.hex, nullptr, 16) < std::stoul(b.hex, nullptr, 16);
  });
  return out;
}

}  // namespace inklearn::bench
