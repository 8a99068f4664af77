// Parsing of hanzi-writer-data documents: SVG stroke paths (absolute M/L/Q/C/Z) and medians.
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "inklearn/core/errors.hpp"
#include "inklearn/glyph/glyph.hpp"

namespace inklearn::glyph {
namespace {

// ---- SVG path parsing ------------------------------------------------------------------------

class PathParser {
 public:
  PathParser(const std::string& d, const std::string& where) : d_(d), where_(where) {}

  Path parse() {
    Path path;
    char command = 0;
    for (skip_separators(); pos_ < d_.size(); skip_separators()) {
      const char c = d_[pos_];
      if (std::isalpha(static_cast<unsigned char>(c))) {
        ++pos_;
        command = c;
        if (path.empty() && command != 'M') fail("the path must start with 'M', not '" + std::string(1, c) + "'");
        if (command == 'Z') {
          PathCommand close;
          close.op = PathCommand::Op::kClose;
          path.push_back(close);
          continue;
        }
        if (std::string("MLQC").find(command) == std::string::npos)
          fail(std::string("unsupported path command '") + c +
               "' (only absolute M, L, Q, C and Z are in the hanzi-writer-data format)");
      } else if (command == 0 || command == 'Z') {
        fail("a number without a command letter");
      }
      path.push_back(read_command(command));
      if (command == 'M') command = 'L';  // SVG: further pairs after M are line-to's
    }
    if (path.empty()) fail("the path is empty");
    return path;
  }

 private:
  PathCommand read_command(char command) {
    PathCommand cmd;
    int n = 1;
    switch (command) {
      case 'M':
        cmd.op = PathCommand::Op::kMove;
        break;
      case 'L':
        cmd.op = PathCommand::Op::kLine;
        break;
      case 'Q':
        cmd.op = PathCommand::Op::kQuad;
        n = 2;
        break;
      default:
        cmd.op = PathCommand::Op::kCubic;
        n = 3;
        break;
    }
    for (int k = 0; k < n; ++k) {
      const double x = read_number(command);
      const double y = read_number(command);
      cmd.points[static_cast<std::size_t>(k)] = {x, y};
    }
    return cmd;
  }

  double read_number(char command) {
    skip_separators();
    double value = 0;
    const char* first = d_.data() + pos_;
    const auto [ptr, ec] = std::from_chars(first, d_.data() + d_.size(), value);
    if (ec != std::errc() || !std::isfinite(value)) fail(std::string("expected a finite number for '") + command + "'");
    if (std::fabs(value) > kMaxCoordinate)
      fail("the coordinate " + std::string(first, ptr) + " is far outside the 1024-unit em box (limit +-" +
           std::to_string(static_cast<int>(kMaxCoordinate)) + ")");
    pos_ += static_cast<std::size_t>(ptr - first);
    return value;
  }

  void skip_separators() {
    while (pos_ < d_.size() && (std::isspace(static_cast<unsigned char>(d_[pos_])) || d_[pos_] == ',')) ++pos_;
  }

  [[noreturn]] void fail(const std::string& what) const {
    throw DataError(where_ + ": " + what + " at offset " + std::to_string(pos_) + " of the path");
  }

  const std::string& d_;
  const std::string& where_;
  std::size_t pos_ = 0;
};

Eigen::MatrixXd parse_median(const nlohmann::json& m, const std::string& where) {
  if (!m.is_array() || m.size() < 2) throw DataError(where + ": a median must be an array of at least 2 [x, y] points");
  Eigen::MatrixXd out(static_cast<Eigen::Index>(m.size()), 2);
  for (std::size_t i = 0; i < m.size(); ++i) {
    const auto& p = m[i];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number())
      throw DataError(where + ", point " + std::to_string(i) + ": expected [x, y] numbers, got " + p.dump());
    out(static_cast<Eigen::Index>(i), 0) = p[0].get<double>();
    out(static_cast<Eigen::Index>(i), 1) = p[1].get<double>();
  }
  if (!out.allFinite()) throw DataError(where + ": a median point is not finite");
  if (out.cwiseAbs().maxCoeff() > kMaxCoordinate)
    throw DataError(where + ": a median point is far outside the 1024-unit em box (limit +-" +
                    std::to_string(static_cast<int>(kMaxCoordinate)) + ")");
  return out;
}

}  // namespace

Path parse_svg_path(const std::string& d, const std::string& where) { return PathParser(d, where).parse(); }

Glyph parse_glyph(const nlohmann::json& doc, const std::string& source) {
  if (!doc.is_object()) throw DataError(source + ": a character document must be a JSON object");
  for (const char* key : {"strokes", "medians"}) {
    if (!doc.contains(key)) throw DataError(source + ": the key \"" + key + "\" is missing");
    if (!doc.at(key).is_array()) throw DataError(source + ": \"" + key + "\" must be an array");
  }
  const auto& strokes = doc.at("strokes");
  const auto& medians = doc.at("medians");
  if (strokes.empty()) throw DataError(source + ": the document has no strokes");
  if (strokes.size() > kMaxStrokes)
    throw DataError(source + ": the document has " + std::to_string(strokes.size()) +
                    " strokes; a character has at most " + std::to_string(kMaxStrokes));
  if (strokes.size() != medians.size())
    throw DataError(source + ": " + std::to_string(strokes.size()) + " strokes but " + std::to_string(medians.size()) +
                    " medians");
  Glyph g;
  for (std::size_t i = 0; i < strokes.size(); ++i) {
    const std::string where = source + ": stroke " + std::to_string(i + 1);
    if (!strokes[i].is_string()) throw DataError(where + ": the outline must be an SVG path string");
    g.strokes.push_back(parse_svg_path(strokes[i].get<std::string>(), where));
    g.medians.push_back(parse_median(medians[i], where + " median"));
  }
  if (doc.contains("radStrokes")) {
    const auto& rad = doc.at("radStrokes");
    if (!rad.is_array()) throw DataError(source + ": \"radStrokes\" must be an array of stroke indices");
    for (const auto& r : rad) {
      if (!r.is_number_integer() || r.get<long long>() < 0 ||
          r.get<long long>() >= static_cast<long long>(strokes.size()))
        throw DataError(source + ": \"radStrokes\" holds " + r.dump() + ", not a stroke index below " +
                        std::to_string(strokes.size()));
      g.radical_strokes.push_back(r.get<int>());
    }
  }
  return g;
}

Glyph load_glyph(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw DataError(file.string() + ": cannot open the character document");
  std::ostringstream text;
  text << in.rdbuf();
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception& e) {
    throw DataError(file.string() + ": not valid JSON (" + e.what() + ")");
  }
  return parse_glyph(doc, file.string());
}

}  // namespace inklearn::glyph
