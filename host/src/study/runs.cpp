#include "inklearn/host/study_runs.hpp"

#include <system_error>

#include "inklearn/core/errors.hpp"

namespace inklearn::host::study {

RunKey run_key(const nlohmann::json& row) {
  return {row.at("item").get<std::string>(), row.at("variant").get<std::string>(), row.at("seed").get<std::uint64_t>()};
}

RunLogContents read_run_log(const std::filesystem::path& file) {
  RunLogContents c;
  std::ifstream in(file, std::ios::binary);
  if (!in) return c;
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t start = 0, line_no = 0;
  while (start < text.size()) {
    ++line_no;
    const std::size_t end = text.find('\n', start);
    const bool complete = end != std::string::npos;
    const std::string line = text.substr(start, complete ? end - start : std::string::npos);
    const std::size_t next = complete ? end + 1 : text.size();
    const bool last = next >= text.size();
    if (line.find_first_not_of(" \t\r") == std::string::npos) {  // blank line
      if (complete) c.valid_bytes = next;
      start = next;
      continue;
    }
    nlohmann::json row = nlohmann::json::parse(line, nullptr, false);
    const bool good = !row.is_discarded() && row.is_object() && row.contains("item") && row.contains("variant") &&
                      row.contains("seed") && row["seed"].is_number_unsigned();
    if (!good || !complete) {
      if (last) {
        c.partial_tail = true;
        break;
      }
      throw DataError(file.string() + ":" + std::to_string(line_no) +
                      ": not a run record (a JSON object with item, variant and seed); the file is damaged");
    }
    c.rows.push_back(std::move(row));
    c.valid_bytes = next;
    start = next;
  }
  return c;
}

std::set<RunKey> completed_runs(const RunLogContents& contents) {
  std::set<RunKey> keys;
  for (const auto& row : contents.rows) keys.insert(run_key(row));
  return keys;
}

RunLog::RunLog(std::filesystem::path file, std::uintmax_t keep_bytes) : file_(std::move(file)) {
  std::error_code ec;
  if (std::filesystem::exists(file_, ec)) {
    std::filesystem::resize_file(file_, keep_bytes, ec);
    if (ec) throw DataError(file_.string() + ": cannot cut off the partial last line (" + ec.message() + ")");
  }
  out_.open(file_, std::ios::binary | std::ios::app);
  if (!out_) throw DataError(file_.string() + ": cannot open for writing");
}

void RunLog::append(const nlohmann::json& row) {
  const std::string line = row.dump() + "\n";
  const std::lock_guard<std::mutex> lock(mutex_);
  out_.write(line.data(), static_cast<std::streamsize>(line.size()));
  if (!out_.flush()) throw DataError(file_.string() + ": cannot write a run record (disk full?)");
}

}  // namespace inklearn::host::study
