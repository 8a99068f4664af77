// The `inklearn` program: everything lives in inklearn_host_lib (see commands.hpp).
#include <csignal>
#include <iostream>

#include "inklearn/host/commands.hpp"
#include "inklearn/host/results_dir.hpp"

int main(int argc, char** argv) {
  // Past a file-size limit (ulimit -f) the kernel would kill the program with SIGXFSZ, leaving a
  // half-written results folder; ignored, the write fails with EFBIG and is reported like a full disk.
  std::signal(SIGXFSZ, SIG_IGN);
  // Interrupted (Ctrl-C, SIGTERM, SIGHUP): the temporary results folders go, then the program
  // ends with 128 + the signal.
  inklearn::host::clean_up_on_interrupt();
  try {
    return inklearn::host::run_cli(argc, argv, std::cout, std::cerr);
  } catch (...) {  // run_cli reports every error itself; this only guards against the unforeseen
    std::cerr << "inklearn: error: unknown failure\n";
    return 1;
  }
}
