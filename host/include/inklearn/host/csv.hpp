#pragma once
/// \file csv.hpp
/// Plain numeric CSV: reading point sets (`inklearn fit --data`) and writing result tables.
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace inklearn::host {

/// Reads a point set: comma-separated numbers, one point per row, all rows with the same number
/// of columns. The first line may be a header (it is one when none of its fields is a number).
/// Blank lines and surrounding spaces are ignored; '\r' line ends are accepted.
/// \returns N x D matrix (N >= 1, D >= 1).
/// \throws DataError naming the file and the line: missing file, no data rows, a ragged row, a
/// field that is not a number, NaN or infinity.
Eigen::MatrixXd read_points_csv(const std::filesystem::path& file);
/// The same from a stream; `name` stands for the file in the messages.
Eigen::MatrixXd read_points_csv(std::istream& in, const std::string& name);

/// Formats `value` with the shortest text that reads back to the same double.
std::string format_number(double value);

/// Writes `rows` as CSV with a header line (`header.size()` must equal the column count).
/// \throws DataError when the file cannot be written.
void write_csv(const std::filesystem::path& file, const std::vector<std::string>& header, const Eigen::MatrixXd& rows);

}  // namespace inklearn::host
