// Worker processes of a study (see workers.hpp).
#include "study/workers.hpp"
#include "io/posix.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <deque>
#include <exception>
#include <list>

#include "inklearn/core/errors.hpp"

namespace inklearn::host::study {
namespace {

using Clock = std::chrono::steady_clock;

// A stretch of one group still to run: tasks [from, end) of groups[group].
struct Segment {
  std::size_t group, from, end;
};

// A running worker and what it has reported so far.
struct Slot {
  pid_t pid = -1;
  int fd = -1;
  Segment seg{};
  std::size_t next = 0;  // index of the run in progress (the rows before it have arrived)
  std::string buffer;    // bytes of a row not yet complete
  Clock::time_point last;
  bool timed_out = false;
};

// The address space the process has mapped now (bytes), from /proc/self/statm.
std::uint64_t mapped_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  unsigned long long pages = 0;
  if (f != nullptr) {
    if (std::fscanf(f, "%llu", &pages) != 1) pages = 0;
    std::fclose(f);
  }
  return pages * static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE));
}

// The child: its limits, then its runs, each row one line on `fd`. Never returns.
[[noreturn]] void child_main(int fd, const std::vector<Task>& tasks, const Segment& seg, const WorkerLimits& limits,
                             const WorkerCalls& calls) {
  std::signal(SIGPIPE, SIG_DFL);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // a killed study takes its workers with it
  if (::getppid() == 1) ::_exit(5);    // ... also when it died before the line above
  const rlimit no_core{0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);  // a crashing plugin leaves no core file per run
  if (limits.run_memory_mb > 0) {
    const rlim_t cap = mapped_bytes() + (static_cast<rlim_t>(limits.run_memory_mb) << 20);
    const rlimit as{cap, cap};
    ::setrlimit(RLIMIT_AS, &as);
  }
  int status = 0;
  try {
    FitCache fits;
    for (std::size_t i = seg.from; i < seg.end && status == 0; ++i) {
      const std::string line =
          calls.run(tasks[i], fits).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
      if (!write_all(fd, line)) status = 3;
    }
  } catch (...) {
    status = 4;
  }
  ::_exit(status);  // no static destructors, no flushing of the parent's buffers
}

std::string signal_text(int sig) {
  const char* abbrev = ::sigabbrev_np(sig);
  const char* text = ::strsignal(sig);
  return std::string("SIG") + (abbrev != nullptr ? abbrev : std::to_string(sig)) + " (" +
         (text != nullptr ? text : "unknown signal") + ")";
}

// Why a worker that ended with `status` did not finish its run.
std::string death_reason(int status, const Slot& s, const WorkerLimits& limits) {
  char seconds[32];
  std::snprintf(seconds, sizeof seconds, "%g", limits.run_seconds);
  if (s.timed_out)
    return std::string("exceeded the per-run time limit of ") + seconds +
           " s (limits.run_seconds, --run-timeout); its worker process was killed";
  if (WIFSIGNALED(status)) {
    std::string why = "the worker process died of signal " + signal_text(WTERMSIG(status)) + " in this run";
    if (WTERMSIG(status) == SIGKILL) why += " (killed from outside the study, e.g. by the out-of-memory killer)";
    return why;
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0)
    return "the worker process exited with status " + std::to_string(WEXITSTATUS(status)) + " in this run";
  return "the worker process ended before reporting this run";
}

class Pool {
 public:
  Pool(const std::vector<std::vector<Task>>& groups, const WorkerLimits& limits, const WorkerCalls& calls)
      : groups_(groups), limits_(limits), calls_(calls) {
    for (std::size_t g = 0; g < groups.size(); ++g)
      if (!groups[g].empty()) queue_.push_back({g, 0, groups[g].size()});
  }
  ~Pool() {
    for (Slot& s : slots_) {  // only after an error: stop what still runs
      if (s.fd >= 0) ::close(s.fd);
      if (s.pid <= 0) continue;
      ::kill(s.pid, SIGKILL);
      int status = 0;
      while (::waitpid(s.pid, &status, 0) < 0 && errno == EINTR) {}
    }
  }

  void run() {
    while (!queue_.empty() || !slots_.empty()) {
      while (slots_.size() < static_cast<std::size_t>(std::max(limits_.jobs, 1)) && !queue_.empty()) {
        start(queue_.front());
        queue_.pop_front();
      }
      wait_for_events();
    }
  }

 private:
  void start(const Segment& seg) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0)
      throw DataError(std::string("cannot create a pipe for a worker process: ") + std::strerror(errno));
    std::fflush(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) {
      ::close(fds[0]);
      ::close(fds[1]);
      throw DataError(std::string("cannot start a worker process: ") + std::strerror(errno));
    }
    if (pid == 0) {
      ::close(fds[0]);
      for (const Slot& s : slots_) ::close(s.fd);
      child_main(fds[1], groups_[seg.group], seg, limits_, calls_);
    }
    ::close(fds[1]);
    Slot s;
    s.pid = pid;
    s.fd = fds[0];
    s.seg = seg;
    s.next = seg.from;
    s.last = Clock::now();
    slots_.push_back(std::move(s));
  }

  int poll_timeout_ms() const {
    if (limits_.run_seconds <= 0) return -1;
    double soonest = 1e9;
    const auto now = Clock::now();
    for (const Slot& s : slots_)
      if (!s.timed_out)
        soonest = std::min(soonest, limits_.run_seconds - std::chrono::duration<double>(now - s.last).count());
    if (soonest >= 1e9) return -1;
    return static_cast<int>(std::clamp(soonest * 1000.0 + 1.0, 0.0, 3.6e6));
  }

  void wait_for_events() {
    std::vector<pollfd> fds;
    for (const Slot& s : slots_) fds.push_back({s.fd, POLLIN, 0});
    const int n = ::poll(fds.data(), fds.size(), poll_timeout_ms());
    if (n < 0 && errno != EINTR)
      throw DataError(std::string("waiting for the worker processes: ") + std::strerror(errno));
    auto it = slots_.begin();
    for (std::size_t k = 0; k < fds.size(); ++k) {
      Slot& s = *it;
      bool ended = false;
      if (n > 0 && (fds[k].revents & (POLLIN | POLLHUP | POLLERR)) != 0) ended = drain(s);
      if (!ended && !s.timed_out && limits_.run_seconds > 0 &&
          std::chrono::duration<double>(Clock::now() - s.last).count() >= limits_.run_seconds) {
        ::kill(s.pid, SIGKILL);  // its pipe then closes, and finish() records the run
        s.timed_out = true;
      }
      if (ended) {
        finish(s);
        it = slots_.erase(it);
      } else {
        ++it;
      }
    }
  }

  // Reads what the worker sent; passes on its complete rows. True at the end of its pipe.
  bool drain(Slot& s) {
    char chunk[65536];
    const ssize_t n = ::read(s.fd, chunk, sizeof chunk);
    if (n < 0) return errno != EINTR && errno != EAGAIN;
    if (n == 0) return true;
    s.buffer.append(chunk, static_cast<std::size_t>(n));
    std::size_t start = 0, end;
    while ((end = s.buffer.find('\n', start)) != std::string::npos) {
      nlohmann::json row = nlohmann::json::parse(s.buffer.substr(start, end - start), nullptr, false);
      start = end + 1;
      if (row.is_discarded() || !row.is_object()) {  // cannot happen short of memory corruption
        ::kill(s.pid, SIGKILL);
        continue;
      }
      ++s.next;
      s.last = Clock::now();
      calls_.done(row);
    }
    s.buffer.erase(0, start);
    return false;
  }

  // The worker's pipe is closed: collect it; a run it did not report failed with the reason.
  void finish(Slot& s) {
    ::close(s.fd);
    s.fd = -1;
    int status = 0;
    while (::waitpid(s.pid, &status, 0) < 0 && errno == EINTR) {}
    s.pid = -1;
    if (s.next >= s.seg.end) return;
    const std::vector<Task>& tasks = groups_[s.seg.group];
    calls_.done(calls_.failed(tasks[s.next], death_reason(status, s, limits_),
                              std::chrono::duration<double>(Clock::now() - s.last).count()));
    if (s.next + 1 < s.seg.end) queue_.push_front({s.seg.group, s.next + 1, s.seg.end});
  }

  const std::vector<std::vector<Task>>& groups_;
  WorkerLimits limits_;
  const WorkerCalls& calls_;
  std::deque<Segment> queue_;
  std::list<Slot> slots_;
};

}  // namespace

void run_in_workers(const std::vector<std::vector<Task>>& groups, const WorkerLimits& limits,
                    const WorkerCalls& calls) {
  Pool pool(groups, limits, calls);
  pool.run();
}

}  // namespace inklearn::host::study
