#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/csv.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using Catch::Matchers::Contains;
using inklearn::host::read_points_csv;

namespace {
fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = inklearn::test::scratch(name);
  std::ofstream(p) << text;
  return p;
}
}  // namespace

TEST_CASE("csv: numbers with an optional header, blank lines and CRLF") {
  const auto m = read_points_csv(write_file("header.csv", "x, y ,z\r\n1,2,3\r\n\r\n-4.5, 5e-1 ,+6\n"));
  REQUIRE(m.rows() == 2);
  REQUIRE(m.cols() == 3);
  CHECK(m(0, 2) == 3.0);
  CHECK(m(1, 0) == -4.5);
  CHECK(m(1, 1) == 0.5);
  CHECK(m(1, 2) == 6.0);
  const auto no_header = read_points_csv(write_file("plain.csv", "1\n2\n3\n"));
  CHECK(no_header.rows() == 3);
  CHECK(no_header.cols() == 1);
}

TEST_CASE("csv: bad files are DataErrors naming the file and the line") {
  CHECK_THROWS_WITH(read_points_csv(write_file("ragged.csv", "x,y\n1,2\n3\n")),
                    Contains("ragged.csv:3") && Contains("ragged row"));
  CHECK_THROWS_WITH(read_points_csv(write_file("nan.csv", "1,2\nnan,4\n")),
                    Contains("nan.csv:2") && Contains("finite"));
  CHECK_THROWS_WITH(read_points_csv(write_file("inf.csv", "1,inf\n")), Contains("inf.csv:1") && Contains("finite"));
  CHECK_THROWS_WITH(read_points_csv(write_file("word.csv", "a,b\n1,2\n3,abc\n")),
                    Contains("word.csv:3") && Contains("'abc'") && Contains("not a number"));
  CHECK_THROWS_WITH(read_points_csv(write_file("second_header.csv", "1,2\nx,y\n")), Contains("second_header.csv:2"));
  CHECK_THROWS_WITH(read_points_csv(write_file("empty_field.csv", "1,,3\n")), Contains("empty_field.csv:1"));
  CHECK_THROWS_WITH(read_points_csv(write_file("empty.csv", "")), Contains("empty.csv") && Contains("no data rows"));
  CHECK_THROWS_WITH(read_points_csv(write_file("only_header.csv", "x,y\n")), Contains("no data rows"));
  CHECK_THROWS_AS(read_points_csv("/nonexistent/points.csv"), inklearn::DataError);
}

TEST_CASE("csv: written tables read back exactly") {
  Eigen::MatrixXd m(2, 2);
  m << 0.1, -1e-300, 1.0 / 3.0, 12345678.9;
  const fs::path p = inklearn::test::scratch("roundtrip.csv");
  inklearn::host::write_csv(p, {"a", "b"}, m);
  const auto back = read_points_csv(p);
  CHECK(back == m);
  CHECK_THROWS_AS(inklearn::host::write_csv(p, {"a"}, m), inklearn::DataError);
}
