#pragma once
// The HTML of the report page: the embedded script and style, the data document, nothing else.
#include <string>

#include <nlohmann/json.hpp>

namespace inklearn::host::report {

/// The whole page. `data` goes into a <script type="application/json"> element ("</" escaped).
std::string render_page(const std::string& title, const nlohmann::json& data);

/// `text` with & < > " escaped for HTML.
std::string html_escape(const std::string& text);

}  // namespace inklearn::host::report
