// The report page's HTML (see page.hpp).
#include "report/page.hpp"

#include <stdexcept>

#include "report/assets.hpp"

namespace inklearn::host::report {

std::string_view asset(std::string_view name) {
  for (std::size_t i = 0; i < detail::kEmbeddedAssetCount; ++i)
    if (name == detail::kEmbeddedAssets[i].name) return detail::kEmbeddedAssets[i].text;
  throw std::logic_error("report asset '" + std::string(name) + "' was not embedded by the build");
}

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  return out;
}

namespace {

// The header, written here rather than by the script so that it is painted at once, before the
// browser has parsed the data: name, description, counts, and what is missing.
std::string header_html(const nlohmann::json& data) {
  const nlohmann::json& s = data.at("study");
  const nlohmann::json& st = data.at("status");
  const auto n = [&](const char* k) { return st.at(k).get<std::size_t>(); };
  std::string runs = std::to_string(n("ok")) + " ok, " + std::to_string(n("failed")) + " failed";
  if (n("not_run") > 0) runs += ", " + std::to_string(n("not_run")) + " not run";
  if (n("folder_missing") > 0) runs += ", " + std::to_string(n("folder_missing")) + " without their folder";
  std::string line = "pipeline " + s.at("pipeline").get<std::string>() + " · " +
                     std::to_string(s.at("items").get<std::size_t>()) + " items × " +
                     std::to_string(s.at("seeds").size()) + " seeds × " + std::to_string(s.at("variants").size()) +
                     " variants · runs: " + runs + " · data " + s.at("data_dir").get<std::string>();
  if (!s.at("created_utc").get<std::string>().empty()) line += " · started " + s.at("created_utc").get<std::string>();
  const nlohmann::json& host = s.at("host");
  if (host.contains("version"))
    line +=
        " · inklearn " + host["version"].get<std::string>() +
        (host.value("git_revision", std::string()).empty() ? "" : " (" + host["git_revision"].get<std::string>() + ")");
  std::string h = "<header class=\"top\">\n<h1>Study " + html_escape(s.at("name").get<std::string>()) + "</h1>\n<p>" +
                  html_escape(s.at("description").get<std::string>()) + "</p>\n<p>" + html_escape(line) + "</p>\n";
  if (!st.at("notes").empty()) {
    h += "<div class=\"notes\" id=\"notes\"><strong>What is missing</strong><ul>";
    for (const auto& note : st.at("notes")) h += "<li>" + html_escape(note.get<std::string>()) + "</li>";
    h += "</ul></div>\n";
  }
  return h + "</header>\n";
}

}  // namespace

std::string render_page(const std::string& title, const nlohmann::json& data) {
  std::string json = data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string safe;  // "</script>" must not end the element early; "<\/" is the same JSON string
  safe.reserve(json.size() + 64);
  for (std::size_t i = 0; i < json.size(); ++i) {
    safe += json[i];
    if (json[i] == '<' && i + 1 < json.size() && json[i + 1] == '/') safe += '\\';
  }
  std::string page;
  page.reserve(safe.size() + 128 * 1024);
  page +=
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      // Nothing may be fetched: scripts and styles are inline, pictures are data: URIs or
      // files of the study folder beside the page.
      "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; img-src data: file:; "
      "style-src 'unsafe-inline'; script-src 'unsafe-inline'\">\n<title>";
  page += html_escape(title);
  page += "</title>\n<style>\n";
  page += asset("report.css");
  page += "</style>\n</head>\n<body>\n";
  page += header_html(data);
  page +=
      "<div id=\"app\"><noscript>This report draws its tables and plots with "
      "JavaScript; the same numbers are in summary.md and summary.csv of the study folder.</noscript></div>\n"
      "<script type=\"application/json\" id=\"inklearn-data\">";
  page += safe;
  page += "</script>\n<script>\n";
  page += asset("plots.js");
  page += asset("table.js");
  page += asset("report.js");
  page += "</script>\n</body>\n</html>\n";
  return page;
}

}  // namespace inklearn::host::report
