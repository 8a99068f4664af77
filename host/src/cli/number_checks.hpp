#pragma once
// CLI11 checks of the numeric options of `inklearn` (cli.cpp, study/cli_options.cpp): CLI11
// itself reads "-1" into an unsigned option as 18446744073709551615, "nan" into a double, and
// "010" as octal; these refuse such values with a message that names the option (CLI11 prefixes
// it), the value and what is allowed, before the value is converted.
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace inklearn::host::cli {

/// A whole number written in decimal digits only (no sign), at least `min`.
inline CLI::Validator whole_number(unsigned long long min, const std::string& meaning = "") {
  const std::string allowed = "a whole number (decimal digits) of at least " + std::to_string(min) + meaning;
  return CLI::Validator(
      [min, allowed](std::string& text) -> std::string {
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
          return "expected " + allowed + ", got '" + text + "'";
        errno = 0;
        const unsigned long long value = std::strtoull(text.c_str(), nullptr, 10);
        if (errno == ERANGE) return "'" + text + "' is too large; expected " + allowed;
        if (value < min) return "expected " + allowed + ", got " + text;
        text = std::to_string(value);  // "007" -> "7": CLI11 would read a leading 0 as octal
        return "";
      },
      allowed);
}

/// A finite number, >= 0 (`zero_allowed`, e.g. "0 = no limit") or > 0.
inline CLI::Validator finite_number(bool zero_allowed, const std::string& meaning = "") {
  const std::string allowed = std::string("a finite number ") + (zero_allowed ? ">= 0" : "> 0") + meaning;
  return CLI::Validator(
      [zero_allowed, allowed](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const double value = text.empty() ? 0.0 : std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size()) return "expected " + allowed + ", got '" + text + "'";
        if (!std::isfinite(value) || errno == ERANGE)
          return "expected " + allowed + ", got '" + text + "' (not finite)";
        if (value < 0 || (value == 0 && !zero_allowed)) return "expected " + allowed + ", got " + text;
        return "";
      },
      allowed);
}

}  // namespace inklearn::host::cli
