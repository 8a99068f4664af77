#include "inklearn/glyph/package.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <system_error>

#include "inklearn/core/errors.hpp"

namespace inklearn::glyph {

namespace fs = std::filesystem;

long single_code_point(const std::string& s) {
  const auto* b = reinterpret_cast<const unsigned char*>(s.data());
  if (s.empty()) return -1;
  const std::size_t len = b[0] < 0x80             ? 1
                          : (b[0] & 0xE0) == 0xC0 ? 2
                          : (b[0] & 0xF0) == 0xE0 ? 3
                          : (b[0] & 0xF8) == 0xF0 ? 4
                                                  : 0;
  if (len == 0 || len != s.size()) return -1;
  long cp = len == 1 ? b[0] : b[0] & (0x7F >> len);
  for (std::size_t i = 1; i < len; ++i) {
    if ((b[i] & 0xC0) != 0x80) return -1;
    cp = (cp << 6) | (b[i] & 0x3F);
  }
  return cp;
}

std::string utf8_of(long cp) {
  if (cp < 0x80) return std::string(1, static_cast<char>(cp));
  if (cp < 0x800) return {static_cast<char>(0xC0 | (cp >> 6)), static_cast<char>(0x80 | (cp & 0x3F))};
  if (cp < 0x10000)
    return {static_cast<char>(0xE0 | (cp >> 12)), static_cast<char>(0x80 | ((cp >> 6) & 0x3F)),
            static_cast<char>(0x80 | (cp & 0x3F))};
  return {static_cast<char>(0xF0 | (cp >> 18)), static_cast<char>(0x80 | ((cp >> 12) & 0x3F)),
          static_cast<char>(0x80 | ((cp >> 6) & 0x3F)), static_cast<char>(0x80 | (cp & 0x3F))};
}

bool is_hex_code(const std::string& s) {
  return s.size() >= 4 && s.size() <= 6 &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isxdigit(c) != 0; });
}

bool is_scalar_value(long cp) { return cp >= 0 && cp <= 0x10FFFF && !(cp >= 0xD800 && cp <= 0xDFFF); }

std::string hex_of(const std::string& spec) {
  std::string s = spec;
  if (s.size() > 2 && (s[0] == 'U' || s[0] == 'u') && s[1] == '+') s = s.substr(2);
  if (is_hex_code(s)) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
  }
  const long cp = single_code_point(spec);
  if (cp < 0) return "";
  char hex[24];
  std::snprintf(hex, sizeof hex, "%04lx", cp);
  return hex;
}

fs::path package_dir() {
  if (const char* env = std::getenv("INKLEARN_HANZI_DIR"); env != nullptr && *env != '\0') return fs::path(env);
  const char* home = std::getenv("HOME");
  return fs::path(home != nullptr && *home != '\0' ? home : "/root") / ".cache/inklearn/hanzi-writer-data";
}

fs::path resolve_data_dir(const std::string& name, const fs::path& base) {
  if (name == kPackageToken) {
    const fs::path dir = package_dir();
    std::error_code ec;
    if (!fs::is_directory(dir, ec))
      throw DataError(std::string(kPackageToken) + ": the hanzi-writer-data package is not installed in " +
                      dir.string() + " (run scripts/setup-hanzi.sh, or point INKLEARN_HANZI_DIR at its folder)");
    return dir;
  }
  const fs::path p(name);
  return (p.is_absolute() ? p : base / p).lexically_normal();
}

}  // namespace inklearn::glyph
