#pragma once
/// \file char_files.hpp
/// The character documents of a data folder: both hex-named copies (6c34.json, as in
/// tests/data/hanzi) and the character-named files of the npm package (水.json).
#include <filesystem>
#include <string>
#include <vector>

namespace inklearn::bench {

struct CharFile {
  std::filesystem::path json;
  std::string hex;  ///< lowercase hexadecimal code point, e.g. "6c34"
};

/// Every character document of `dir`, sorted by code point; package.json and other JSON files
/// whose name is neither a hex code point nor a single character are skipped.
std::vector<CharFile> list_characters(const std::filesystem::path& dir);

}  // namespace inklearn::bench
