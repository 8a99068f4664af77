// Fuzz target: a LASA .mat file (MATLAB v5/v7: a cell 'demos' of structs with pos and t) read
// through matio by host/src/io/lasa_data.cpp.
#include <cstddef>
#include <cstdint>

#include "fuzz_support.hpp"
#include "inklearn/host/lasa_data.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const inklearn::fuzz::TempInput input(data, size, "-shape.mat");
  inklearn::fuzz::expect_clean([&] { (void)inklearn::host::read_lasa_shape(input.path()); });
  return 0;
}
