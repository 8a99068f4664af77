// Fuzz target: a hanzi-writer-data entry (<char>.json: SVG stroke paths, medians, radStrokes),
// parsed, flattened to a 64 x 64 image and rasterised, as the character pipeline does.
#include <cstddef>
#include <cstdint>

#include <nlohmann/json.hpp>

#include "fuzz_support.hpp"
#include "inklearn/glyph/glyph.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const nlohmann::json doc = nlohmann::json::parse(data, data + size, nullptr, false);
  if (doc.is_discarded()) return 0;  // not JSON: load_glyph's DataError, nothing of the glyph code runs
  inklearn::fuzz::expect_clean([&] {
    const auto glyph = inklearn::glyph::parse_glyph(doc, "fuzz");
    (void)inklearn::glyph::rasterise(inklearn::glyph::to_pixels(glyph, 64, 64));
  });
  return 0;
}
