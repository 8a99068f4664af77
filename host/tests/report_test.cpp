// The study report (host/src/report): the page's statistics are the summary's, a study folder
// with gaps says what is missing, and the page's data survives being put into HTML.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "inklearn/core/errors.hpp"
#include "inklearn/host/report.hpp"
#include "report/data.hpp"
#include "report/folder.hpp"
#include "report/images.hpp"
#include "report/page.hpp"

namespace fs = std::filesystem;
using namespace inklearn::host::report;

namespace {

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << text;
}

std::string row(const char* item, const char* variant, const char* status, const char* value) {
  return std::string("{\"item\":\"") + item + "\",\"label\":\"" + item + "\",\"variant\":\"" + variant +
         "\",\"seed\":1,\"run_dir\":\"runs/" + item + "/" + variant + "/seed-1\",\"status\":\"" + status +
         "\",\"metrics\":{\"m\":" + value + "},\"unavailable\":{},\"stages\":{},\"seconds\":0.1" +
         (std::string(status) == "failed" ? ",\"error\":\"boom\"" : "") + "}\n";
}

// A study folder of 4 items x 2 variants (X, Y; one metric m, higher is better) as inklearn bench
// writes it: X = 1 2 3 4, Y = 2 3 5 4 on items A B C D.
fs::path study_folder(const std::string& name, const std::string& rows) {
  const fs::path dir = fs::temp_directory_path() / ("inklearn_report_test_" + name);
  fs::remove_all(dir);
  write(dir / "study.resolved.json", R"({"format": "inklearn.study-resolved", "format_version": 1,
    "study_file": "s.json", "name": "toy", "pipeline": "lasa", "data_dir": "data",
    "study": {"name": "toy", "description": "a toy", "ordering": ["X", "Y"],
              "reference": {"source": "a paper", "values": {"Y": {"m": 9.5}}}},
    "items": [{"key": "A", "label": "A", "file": "A.mat"}, {"key": "B", "label": "B", "file": "B.mat"},
              {"key": "C", "label": "C", "file": "C.mat"}, {"key": "D", "label": "D", "file": "D.mat"}],
    "variants": [{"name": "X", "description": "", "config": {}}, {"name": "Y", "description": "", "config": {}}],
    "metrics": [{"id": "m", "name": "M", "better": "higher", "source": "pipeline", "version": "", "params": {}}],
    "seeds": [1]})");
  write(dir / "runs.jsonl", rows);
  for (const char* item : {"A", "B", "C", "D"})
    for (const char* v : {"X", "Y"}) fs::create_directories(dir / "runs" / item / v / "seed-1");
  return dir;
}

const std::string kAllRows = row("A", "X", "ok", "1") + row("B", "X", "ok", "2") + row("C", "X", "ok", "3") +
                             row("D", "X", "ok", "4") + row("A", "Y", "ok", "2") + row("B", "Y", "ok", "3") +
                             row("C", "Y", "ok", "5") + row("D", "Y", "ok", "4");

const nlohmann::json& find_row(const nlohmann::json& rows, const std::string& section, const std::string& variant) {
  for (const auto& r : rows)
    if (r["section"] == section && r["variant"] == variant) return r;
  FAIL("no " << section << " row of " << variant);
  return rows;
}

}  // namespace

TEST_CASE("report: the page's statistics are the summary's", "[report]") {
  const StudyFolder f = read_study_folder(study_folder("stats", kAllRows));
  CHECK(f.notes.size() == 1);  // summary.md was not written
  const nlohmann::json s = summary_data(f);
  const nlohmann::json& x = find_row(s["rows"], "variant", "X");
  CHECK(x["n"] == 4);
  CHECK(x["median"].get<double>() == Approx(2.5));
  CHECK(x["q1"].get<double>() == Approx(1.75));  // numpy's linear quantiles
  CHECK(x["q3"].get<double>() == Approx(3.25));
  CHECK(x["reference"].is_null());
  const nlohmann::json& y = find_row(s["rows"], "variant", "Y");
  CHECK(y["median"].get<double>() == Approx(3.5));
  CHECK(y["reference"].get<double>() == Approx(9.5));
  const nlohmann::json& pair = find_row(s["rows"], "pair", "X");
  CHECK(pair["versus"] == "Y");
  CHECK(pair["share_better"].get<double>() == Approx(0.0));
  CHECK(pair["share_worse"].get<double>() == Approx(0.75));
  CHECK(pair["share_tied"].get<double>() == Approx(0.25));
  // X - Y = -1 -1 -2 0: the zero is dropped, tied ranks 1.5 1.5 3, so the normal approximation:
  // z = -3 / sqrt(3.5 - 6/48), p = erfc(|z| / sqrt 2).
  CHECK(pair["wilcoxon_statistic"].get<double>() == Approx(0.0));
  CHECK(pair["wilcoxon_p"].get<double>() == Approx(0.10247043485974947).epsilon(1e-12));
  CHECK(pair["wilcoxon_method"] == "normal");
  const nlohmann::json& order = find_row(s["rows"], "ordering", "Y ≥ X");
  CHECK(order["share_holds"].get<double>() == Approx(1.0));
  CHECK(s["ordering"]["every_metric"]["holds"] == 4);
  CHECK(s["ordering"]["metrics"][0]["steps"][0]["better"] == "Y");
}

TEST_CASE("report: a study folder with gaps says what is missing", "[report]") {
  // C/Y failed, D/Y was never run (the study was stopped), B/X's folder is gone, and the last
  // line was cut off by a kill.
  const std::string rows = row("A", "X", "ok", "1") + row("B", "X", "ok", "2") + row("C", "X", "ok", "3") +
                           row("D", "X", "ok", "4") + row("A", "Y", "ok", "2") + row("B", "Y", "ok", "3") +
                           row("C", "Y", "failed", "null") + "{\"item\": \"D\", \"var";
  const fs::path dir = study_folder("gaps", rows);
  fs::remove_all(dir / "runs" / "B" / "X");
  const StudyFolder f = read_study_folder(dir);
  CHECK(f.states[0][1] == RunState::kFolderMissing);
  CHECK(f.states[1][2] == RunState::kFailed);
  CHECK(f.states[1][3] == RunState::kNotRun);
  std::string notes;
  for (const auto& n : f.notes) notes += n + "\n";
  CHECK_THAT(notes, Catch::Contains("partly written line"));
  CHECK_THAT(notes, Catch::Contains("1 run is not in runs.jsonl"));
  CHECK_THAT(notes, Catch::Contains("1 recorded run has no run folder any more"));
  const nlohmann::json d = runs_data(f, RunsDataOptions{});
  CHECK(d["status"]["failed"] == 1);
  CHECK(d["status"]["not_run"] == 1);
  CHECK(d["status"]["folder_missing"] == 1);
  REQUIRE(d["errors"].size() == 1);
  CHECK(d["errors"][0]["error"] == "boom");
  CHECK(d["values"][0][1][2].is_null());             // the failed run has no value
  CHECK(d["values"][0][0][1].get<double>() == 2.0);  // a run without its folder keeps its recorded value
  // The report is still written, and says the same.
  const ReportResult r = write_report(ReportOptions{dir, dir / "page.html", 200});
  CHECK(fs::file_size(r.file) == r.bytes);
  CHECK(r.notes.size() == 3);
}

TEST_CASE("report: a folder that is not a study is refused", "[report]") {
  const fs::path dir = fs::temp_directory_path() / "inklearn_report_test_empty";
  fs::remove_all(dir);
  fs::create_directories(dir);
  CHECK_THROWS_AS(write_report(ReportOptions{dir, {}, 200}), inklearn::DataError);
  CHECK_THROWS_WITH(write_report(ReportOptions{dir, {}, 200}), Catch::Contains("no study.resolved.json"));
  CHECK_THROWS_WITH(write_report(ReportOptions{dir / "nope", {}, 200}), Catch::Contains("no such folder"));
  CHECK_FALSE(fs::exists(dir / "report.html"));
}

TEST_CASE("report: the data survives being put into the page", "[report]") {
  CHECK(base64(reinterpret_cast<const unsigned char*>("foobar"), 6) == "Zm9vYmFy");
  CHECK(base64(reinterpret_cast<const unsigned char*>("fo"), 2) == "Zm8=");
  CHECK(base64(reinterpret_cast<const unsigned char*>("f"), 1) == "Zg==");
  CHECK(page_number(std::nan("")).is_null());
  CHECK(page_number(HUGE_VAL) == "inf");
  CHECK(page_number(1.0 / 3.0, 9).get<double>() == 0.333333333);
  CHECK(html_escape("a<b & \"c\">") == "a&lt;b &amp; &quot;c&quot;&gt;");
  const nlohmann::json data = {
      {"error", "</script><script>alert(1)</script>"},
      {"study",
       {{"name", "a<b"},
        {"description", ""},
        {"pipeline", "lasa"},
        {"items", 1},
        {"seeds", {1}},
        {"variants", nlohmann::json::array()},
        {"data_dir", "d"},
        {"created_utc", ""},
        {"host", nlohmann::json::object()}}},
      {"status", {{"ok", 1}, {"failed", 0}, {"not_run", 0}, {"folder_missing", 0}, {"notes", {"x & y"}}}}};
  const std::string page = render_page("t", data);
  CHECK_THAT(page, Catch::Contains("<h1>Study a&lt;b</h1>"));
  CHECK_THAT(page, Catch::Contains("<li>x &amp; y</li>"));
  const std::size_t start = page.find("id=\"inklearn-data\">") + 19, end = page.find("</script>", start);
  const nlohmann::json back = nlohmann::json::parse(page.substr(start, end - start));
  CHECK(back["error"] == "</script><script>alert(1)</script>");
  CHECK_THAT(page, Catch::Contains("Content-Security-Policy"));
}
