// Fuzz target: an image file read by `inklearn compare` (host/src/io/image.cpp) and by the
// character pipeline (pipelines/character/image.cpp), each with its conversions to 8-bit gray.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "io/image.hpp"
#include "pipelines/character/character.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const inklearn::fuzz::TempInput input(data, size, "-image.png");
  inklearn::fuzz::expect_clean([&] { (void)inklearn::host::load_gray_image(input.path()); });
  inklearn::fuzz::expect_clean([&] { (void)inklearn::host::character::read_image(input.path()); });
  return 0;
}
