// inklearn_lasa_fixtures DIR: writes the LASA-format fixture set of the e2e tests into DIR
// (Synthetic.mat, Synthetic2.mat, NoDemos.mat, NanDemo.mat, OneDemo.mat, NotMat.mat, HugeCell.mat; see
// lasa_fixtures.hpp).
#include <exception>
#include <iostream>

#include "lasa_fixtures.hpp"

int main(int argc, char** argv) {
  // An option (e.g. --help) is not a folder to write into.
  if (argc != 2 || argv[1][0] == '-') {
    std::cerr << "usage: inklearn_lasa_fixtures DIR\n";
    return 2;
  }
  try {
    inklearn::test::write_fixture_set(argv[1]);
  } catch (const std::exception& e) {
    std::cerr << "inklearn_lasa_fixtures: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
