#pragma once
// The committed test characters (tests/data/hanzi) for the registration tests.
#include <string>

#include "inklearn/glyph/glyph.hpp"

namespace inklearn::registration::test {

inline glyph::Glyph character(const std::string& hex) {
  return glyph::load_glyph(std::string(INKLEARN_SOURCE_DIR) + "/tests/data/hanzi/" + hex + ".json");
}

inline const char* const kCharacters[] = {"4e00", "4e59", "5341", "58a8", "6211", "6c34"};

}  // namespace inklearn::registration::test
