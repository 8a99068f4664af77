#include "inklearn/host/study_runs.hpp"
#include "io/posix.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <system_error>

#include "inklearn/core/errors.hpp"

namespace inklearn::host::study {

RunKey run_key(const nlohmann::json& row) {
  return {row.at("item").get<std::string>(), row.at("variant").get<std::string>(), row.at("seed").get<std::uint64_t>()};
}

RunLogContents read_run_log(const std::filesystem::path& file) {
  RunLogContents c;
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw DataError(file.string() + ": is a folder, not the study's run log (a file of JSON lines)");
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
    if (line.find_first_not_of(" \t\r") == std::string::npos) {  // blank line
      if (complete) c.valid_bytes = next;
      start = next;
      continue;
    }
    nlohmann::json row = nlohmann::json::parse(line, nullptr, false);
    const bool good = !row.is_discarded() && row.is_object() && row.contains("item") && row.contains("variant") &&
                      row.contains("seed") && row["seed"].is_number_unsigned();
    // A line is written whole, its newline last: only a last line without one can be a write cut
    // short. A line that has its newline but is not a run record is damage, wherever it is.
    if (!complete) {
      c.partial_tail = true;
      break;
    }
    if (!good)
      throw DataError(file.string() + ":" + std::to_string(line_no) +
                      ": not a run record (a JSON object with item, variant and seed); the file is damaged");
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

namespace {

std::string os_error() { return std::strerror(errno); }

// flock() for the lifetime of the object.
class FileLock {
 public:
  explicit FileLock(int fd) : fd_(fd) {
    while (::flock(fd_, LOCK_EX) != 0 && errno == EINTR) {}
  }
  ~FileLock() { ::flock(fd_, LOCK_UN); }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_;
};

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

RunLog::RunLog(std::filesystem::path file) : file_(std::move(file)) {
  fd_ = ::open(file_.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw DataError(file_.string() + ": cannot open for writing (" + os_error() + ")");
  const FileLock lock(fd_);
  cut_torn_tail();
}

RunLog::~RunLog() {
  if (fd_ < 0) return;
  ::fdatasync(fd_);
  ::close(fd_);
}

// A file that does not end in a newline ends in a line whose writer died (writers hold the lock
// while they write): cut it off at the last newline.
void RunLog::cut_torn_tail() {
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || st.st_size == 0) return;
  const int in = ::open(file_.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0) throw DataError(file_.string() + ": cannot read (" + os_error() + ")");
  off_t keep = st.st_size;
  char buf[4096];
  bool found = false;
  while (keep > 0 && !found) {
    const off_t from = std::max<off_t>(0, keep - static_cast<off_t>(sizeof buf));
    const ssize_t n = ::pread(in, buf, static_cast<std::size_t>(keep - from), from);
    if (n <= 0) break;
    for (ssize_t k = n; k > 0; --k)
      if (buf[k - 1] == '\n') {
        found = true;
        keep = from + k;
        break;
      }
    if (!found) keep = from;
  }
  ::close(in);
  if (keep == st.st_size) return;
  if (::ftruncate(fd_, keep) != 0)
    throw DataError(file_.string() + ": cannot cut off the torn last line (" + os_error() + ")");
  dropped_tail_ = true;
}

void RunLog::append(const nlohmann::json& row) {
  const std::string line = row.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  const std::lock_guard<std::mutex> guard(mutex_);
  const FileLock lock(fd_);
  cut_torn_tail();
  if (!write_all(fd_, line)) throw DataError(file_.string() + ": cannot write a run record (" + os_error() + ")");
  if (now_ns() - last_sync_ns_ > 1'000'000'000) {
    ::fdatasync(fd_);
    last_sync_ns_ = now_ns();
  }
}

std::size_t RunLog::remove_rows(const std::function<bool(const nlohmann::json&)>& drop) {
  const std::lock_guard<std::mutex> guard(mutex_);
  std::string text;
  std::size_t dropped = 0;
  {
    const FileLock lock(fd_);
    for (const auto& row : read_run_log(file_).rows) {
      if (drop(row)) {
        ++dropped;
        continue;
      }
      text += row.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
    }
    if (dropped == 0) return 0;
    const std::filesystem::path tmp = file_.string() + ".rewrite";
    const int out = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const bool written = out >= 0 && write_all(out, text) && ::fsync(out) == 0;
    if (out >= 0) ::close(out);
    if (!written || ::rename(tmp.c_str(), file_.c_str()) != 0)
      throw DataError(file_.string() + ": cannot rewrite the file (" + os_error() + ")");
  }
  ::close(fd_);  // the replaced file's descriptor; appends go to the new one
  fd_ = ::open(file_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) throw DataError(file_.string() + ": cannot open for writing (" + os_error() + ")");
  return dropped;
}

}  // namespace inklearn::host::study
