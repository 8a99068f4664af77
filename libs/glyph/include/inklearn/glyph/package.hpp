#pragma once
/// \file package.hpp
/// How characters are named in data folders and configs (by the character, "水", or by its code
/// point, "6c34" / "U+6C34"), and where the installed hanzi-writer-data package lives (scripts/setup-hanzi.sh puts its 9 574
/// documents, named <char>.json, into one folder), and how configs and studies name it: the data
/// folder "@hanzi-writer-data" stands for that folder, so no config depends on where it is.
#include <filesystem>
#include <string>

namespace inklearn::glyph {

/// The code point of a string holding exactly one UTF-8 encoded character, or -1.
long single_code_point(const std::string& s);

/// The UTF-8 encoding of code point `cp` (0 <= cp <= 0x10FFFF).
std::string utf8_of(long cp);

/// True for a code point that can be a character: 0 to 0x10FFFF, not a UTF-16 surrogate
/// (0xD800 to 0xDFFF).
bool is_scalar_value(long cp);

/// True for 4 to 6 hexadecimal digits (either case).
bool is_hex_code(const std::string& s);

/// "6c34", "6C34", "U+6C34" or "水" -> "6c34" (lower case, at least 4 digits); "" when `spec`
/// names no code point.
std::string hex_of(const std::string& spec);

/// The data-folder name that stands for the installed package.
inline constexpr const char* kPackageToken = "@hanzi-writer-data";

/// `$INKLEARN_HANZI_DIR` when set and not empty, else `$HOME/.cache/inklearn/hanzi-writer-data`
/// (scripts/setup-hanzi.sh's default). Not checked for existence.
std::filesystem::path package_dir();

/// A data folder as a config or study names it: kPackageToken is package_dir(), which must exist
/// (\throws DataError naming the folder and scripts/setup-hanzi.sh); any other name is taken
/// relative to `base` (unless absolute) and returned normalised, unchecked.
std::filesystem::path resolve_data_dir(const std::string& name, const std::filesystem::path& base);

}  // namespace inklearn::glyph
