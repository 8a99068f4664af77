// `inklearn report DIR [--out FILE.html]` (see inklearn/host/report.hpp).
#include "inklearn/host/report.hpp"

#include <chrono>
#include <fstream>
#include <system_error>

#include "inklearn/core/errors.hpp"
#include "io/interrupt.hpp"
#include "report/data.hpp"
#include "report/folder.hpp"
#include "report/page.hpp"

namespace inklearn::host::report {

namespace fs = std::filesystem;

ReportResult write_report(const ReportOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const fs::path dir = fs::absolute(options.study_dir).lexically_normal();
  const StudyFolder folder = read_study_folder(dir);
  const fs::path out = fs::absolute(options.out.empty() ? dir / "report.html" : options.out).lexically_normal();
  std::error_code ec;
  const fs::path page_dir = fs::weakly_canonical(out.parent_path(), ec);
  fs::path base = fs::weakly_canonical(dir, ec).lexically_relative(page_dir);
  if (base.empty()) base = dir;  // another root: an absolute path

  RunsDataOptions ro;
  ro.inline_units = options.inline_units;
  ro.link_base = base;
  nlohmann::json data = runs_data(folder, ro);
  data["summary"] = summary_data(folder);
  data["format"] = "inklearn.report";
  data["format_version"] = 1;
  const std::string page = render_page("Study " + folder.plan.name + " — inklearn report", data);

  if (!fs::is_directory(out.parent_path(), ec))
    throw DataError(out.string() + ": the folder " + out.parent_path().string() + " does not exist");
  const fs::path tmp = fs::absolute(out.string() + ".tmp");
  const int slot = interrupt::remember_path(tmp);  // an interrupted program removes it
  {
    std::ofstream file(tmp, std::ios::binary);
    file.write(page.data(), static_cast<std::streamsize>(page.size()));
    if (!file.flush()) {
      fs::remove(tmp, ec);
      interrupt::forget_path(slot);
      throw DataError(tmp.string() + ": cannot write the report (disk full?)");
    }
  }
  fs::rename(tmp, out, ec);
  interrupt::forget_path(slot);
  if (ec) {
    const std::string reason = ec.message();
    fs::remove(tmp, ec);
    throw DataError(out.string() + ": cannot write the report (" + reason + ")");
  }
  ReportResult r;
  r.file = out;
  r.bytes = page.size();
  r.notes = folder.notes;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace inklearn::host::report
