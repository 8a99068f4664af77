// The `inklearn` program: everything lives in inklearn_host_lib (see commands.hpp).
#include <iostream>

#include "inklearn/host/commands.hpp"

int main(int argc, char** argv) {
  try {
    return inklearn::host::run_cli(argc, argv, std::cout, std::cerr);
  } catch (...) {  // run_cli reports every error itself; this only guards against the unforeseen
    std::cerr << "inklearn: error: unknown failure\n";
    return 1;
  }
}
