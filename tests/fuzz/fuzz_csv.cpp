// Fuzz target: the point CSV of `inklearn fit --data` (host/src/io/csv.cpp).
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz_support.hpp"
#include "inklearn/host/csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  inklearn::fuzz::expect_clean([&] { (void)inklearn::host::read_points_csv(in, "fuzz.csv"); });
  return 0;
}
