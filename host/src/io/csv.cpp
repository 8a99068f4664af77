#include "inklearn/host/csv.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "inklearn/core/errors.hpp"

namespace inklearn::host {
namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) fields.push_back(trim(field));
  if (!line.empty() && line.back() == ',') fields.emplace_back();  // a trailing empty field
  return fields;
}

// Parses the whole field as a double (from_chars: locale-independent, no partial matches).
bool parse_double(const std::string& text, double& value) {
  if (text.empty()) return false;
  const char* begin = text.data();
  if (*begin == '+') ++begin;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(begin, end, value);
  return ec == std::errc() && ptr == end;
}

}  // namespace

Eigen::MatrixXd read_points_csv(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw DataError(file.string() + ": is a folder, not a point file (comma-separated numbers)");
  std::ifstream in(file);
  if (!in) throw DataError(file.string() + ": cannot open the point file (does it exist and is it readable?)");
  return read_points_csv(in, file.string());
}

Eigen::MatrixXd read_points_csv(std::istream& in, const std::string& name) {
  std::vector<double> values;
  std::size_t columns = 0;
  std::size_t rows = 0;
  std::size_t line_no = 0;
  bool first_content_line = true;
  std::string line;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    const auto fields = split_fields(line);
    const std::string where = name + ":" + std::to_string(line_no) + ": ";
    std::vector<double> row(fields.size(), 0.0);
    std::vector<bool> parsed(fields.size(), false);
    bool any_number = false;
    for (std::size_t c = 0; c < fields.size(); ++c) {
      parsed[c] = parse_double(fields[c], row[c]);
      any_number = any_number || parsed[c];
    }
    if (first_content_line) {
      first_content_line = false;
      if (!any_number) continue;  // a header line: no field is a number
    }
    for (std::size_t c = 0; c < fields.size(); ++c) {
      if (!parsed[c])
        throw DataError(where + "field " + std::to_string(c + 1) + " ('" + fields[c] +
                        "') is not a number (only the first line may be a header)");
      if (!std::isfinite(row[c]))
        throw DataError(where + "field " + std::to_string(c + 1) + " is " + fields[c] + "; every value must be finite");
    }
    if (columns == 0) columns = row.size();
    if (row.size() != columns)
      throw DataError(where + "ragged row: " + std::to_string(row.size()) + " fields, the first data row has " +
                      std::to_string(columns));
    values.insert(values.end(), row.begin(), row.end());
    ++rows;
  }
  if (rows == 0) throw DataError(name + ": no data rows (expected comma-separated numbers, one point per line)");
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(columns));
  for (std::size_t r = 0; r < rows; ++r)
    for (std::size_t c = 0; c < columns; ++c)
      out(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = values[r * columns + c];
  return out;
}

std::string format_number(double value) {
  char buffer[32];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  if (ec != std::errc()) return "nan";
  return std::string(buffer, ptr);
}

void write_csv(const std::filesystem::path& file, const std::vector<std::string>& header, const Eigen::MatrixXd& rows) {
  if (static_cast<Eigen::Index>(header.size()) != rows.cols())
    throw DataError(file.string() + ": CSV header has " + std::to_string(header.size()) + " names for " +
                    std::to_string(rows.cols()) + " columns");
  std::ofstream out(file);
  if (!out) throw DataError(file.string() + ": cannot create the file");
  for (std::size_t c = 0; c < header.size(); ++c) out << (c == 0 ? "" : ",") << header[c];
  out << '\n';
  for (Eigen::Index r = 0; r < rows.rows(); ++r) {
    for (Eigen::Index c = 0; c < rows.cols(); ++c) out << (c == 0 ? "" : ",") << format_number(rows(r, c));
    out << '\n';
  }
  if (!out.flush()) throw DataError(file.string() + ": writing failed (disk full?)");
}

}  // namespace inklearn::host
