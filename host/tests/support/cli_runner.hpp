#pragma once
// The host tests' way to run the command line in-process (host::run_cli), with its exit code and
// what it printed.
#include <sstream>
#include <string>
#include <vector>

#include "inklearn/host/commands.hpp"

namespace inklearn::test {

struct CliResult {
  int code;
  std::string out, err;
};

/// `inklearn ARGS...` in this process.
inline CliResult cli(std::vector<std::string> args) {
  args.insert(args.begin(), "inklearn");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = inklearn::host::run_cli(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

}  // namespace inklearn::test
