#pragma once
// A scratch folder per test process (<tmp>/inklearn_host_tests_<pid>/), removed at exit. CTest
// runs every TEST_CASE as its own process, in parallel: fixed /tmp names would collide.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace inklearn::test {

inline std::filesystem::path scratch(const std::string& name) {
  struct Root {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("inklearn_host_tests_" + std::to_string(::getpid()));
    Root() { std::filesystem::create_directories(path); }
    ~Root() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Root root;
  return root.path / name;
}

}  // namespace inklearn::test
