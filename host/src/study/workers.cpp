// Worker processes of a study (see workers.hpp).
#include "study/workers.hpp"
#include "io/interrupt.hpp"
#include "io/posix.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/socket.h>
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
#include <string_view>

#include "inklearn/core/errors.hpp"

namespace inklearn::host::study {
namespace {

using Clock = std::chrono::steady_clock;

// A stretch of one group still to run: tasks [from, end) of groups[group].
struct Segment {
  std::uint64_t group, from, end;
};

// The lines a worker sends between its rows (not JSON, so never taken for a row): after each
// segment, whether it takes another one or ends (to give back what its runs left mapped).
constexpr const char* kReadyLine = "#ready\n";
constexpr const char* kRetiringLine = "#retiring\n";

// A running worker and what it has reported so far.
struct Slot {
  pid_t pid = -1;
  int interrupt_slot = -1;  // pid's entry in the workers an interrupt stops
  int fd = -1;              // a socket both ways: segments to the worker, its rows back
  bool busy = false;        // running `seg` (rows before `next` have arrived)
  bool retiring = false;    // takes no more segments: its end is awaited
  Segment seg{};
  std::uint64_t next = 0;  // index of the run in progress
  std::string buffer;      // bytes of a line not yet complete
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

// The next segment from the parent; false when it has no more (its end of the socket shut).
bool read_segment(int fd, Segment& seg) {
  char* at = reinterpret_cast<char*>(&seg);
  std::size_t left = sizeof seg;
  while (left > 0) {
    const ssize_t n = ::read(fd, at, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    at += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

// The child: its limits, then the segments the parent sends, each run's row one line on `fd`,
// each segment on a fit cache of its own (so what a run gives never depends on which worker ran
// the group before). Never returns.
[[noreturn]] void child_main(int fd, const std::vector<std::vector<Task>>& groups, const WorkerLimits& limits,
                             const WorkerCalls& calls) {
  std::signal(SIGPIPE, SIG_DFL);
  interrupt::forget_all();             // the parent's temporary folders and workers are not this worker's to remove
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // a killed study takes its workers with it
  if (::getppid() == 1) ::_exit(5);    // ... also when it died before the line above
  const rlimit no_core{0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);  // a crashing plugin leaves no core file per run
  const std::uint64_t budget = limits.run_memory_mb << 20;
  const std::uint64_t baseline = mapped_bytes();
  if (budget > 0) {
    const rlimit as{baseline + budget, baseline + budget};
    ::setrlimit(RLIMIT_AS, &as);
  }
  int status = 0;
  try {
    Segment seg{};
    while (status == 0 && read_segment(fd, seg)) {
      FitCache fits;
      const std::vector<Task>& tasks = groups.at(seg.group);
      for (std::uint64_t i = seg.from; i < seg.end && status == 0; ++i) {
        const std::string line =
            calls.run(tasks.at(i), fits).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
        if (!write_all(fd, line)) status = 3;
      }
      // A worker whose runs left more than half of the per-run budget mapped makes way for a
      // fresh one, so what a plugin leaks never counts against a later run's limit.
      const bool retire = budget > 0 && mapped_bytes() > baseline + budget / 2;
      if (status == 0 && !write_all(fd, retire ? kRetiringLine : kReadyLine)) status = 3;
      if (retire) break;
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

// Up to `jobs` long-lived workers, each forked once and given segments one at a time; a worker
// is forked again only when one died (or retired) and work is left.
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
      interrupt::forget_child(s.interrupt_slot);
    }
  }

  void run() {
    while (!queue_.empty() || !slots_.empty()) {
      assign_idle();
      while (slots_.size() < static_cast<std::size_t>(std::max(limits_.jobs, 1)) && !queue_.empty()) {
        start();
        assign_idle();
      }
      wait_for_events();
    }
  }

 private:
  void start() {
    int fds[2];
    if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, fds) != 0)
      throw DataError(std::string("cannot create a socket for a worker process: ") + std::strerror(errno));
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
      child_main(fds[1], groups_, limits_, calls_);
    }
    ::close(fds[1]);
    Slot s;
    s.pid = pid;
    s.interrupt_slot = interrupt::remember_child(pid);  // an interrupted study stops it first
    s.fd = fds[0];
    slots_.push_back(std::move(s));
  }

  // Gives each idle worker the next segment; with none left, tells the idle ones to end.
  void assign_idle() {
    for (Slot& s : slots_) {
      if (s.busy || s.retiring) continue;
      if (queue_.empty()) {
        ::shutdown(s.fd, SHUT_WR);  // the worker reads the end, exits, and its socket closes
        s.retiring = true;
        continue;
      }
      const Segment seg = queue_.front();
      const char* bytes = reinterpret_cast<const char*>(&seg);
      if (::send(s.fd, bytes, sizeof seg, MSG_NOSIGNAL) != static_cast<ssize_t>(sizeof seg)) {
        s.retiring = true;  // it has died: its socket's end is near, the segment waits for another
        continue;
      }
      queue_.pop_front();
      s.busy = true;
      s.seg = seg;
      s.next = seg.from;
      s.last = Clock::now();
    }
  }

  int poll_timeout_ms() const {
    if (limits_.run_seconds <= 0) return -1;
    double soonest = 1e9;
    const auto now = Clock::now();
    for (const Slot& s : slots_)
      if (s.busy && !s.timed_out)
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
      if (!ended && s.busy && !s.timed_out && limits_.run_seconds > 0 &&
          std::chrono::duration<double>(Clock::now() - s.last).count() >= limits_.run_seconds) {
        ::kill(s.pid, SIGKILL);  // its socket then closes, and finish() records the run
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

  // Reads what the worker sent; passes on its complete rows. True at the end of its socket.
  bool drain(Slot& s) {
    char chunk[65536];
    const ssize_t n = ::read(s.fd, chunk, sizeof chunk);
    if (n < 0) return errno != EINTR && errno != EAGAIN;
    if (n == 0) return true;
    s.buffer.append(chunk, static_cast<std::size_t>(n));
    std::size_t start = 0, end;
    while ((end = s.buffer.find('\n', start)) != std::string::npos) {
      const std::string_view line(s.buffer.data() + start, end + 1 - start);
      start = end + 1;
      if (line == kReadyLine || line == kRetiringLine) {
        s.busy = false;
        s.retiring = line == kRetiringLine;
        continue;
      }
      nlohmann::json row = nlohmann::json::parse(line.begin(), line.end(), nullptr, false);
      if (row.is_discarded() || !row.is_object() || !s.busy) {  // cannot happen short of memory corruption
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

  // The worker's socket is closed: collect it; a run it did not report failed with the reason.
  void finish(Slot& s) {
    ::close(s.fd);
    s.fd = -1;
    int status = 0;
    while (::waitpid(s.pid, &status, 0) < 0 && errno == EINTR) {}
    interrupt::forget_child(s.interrupt_slot);
    s.pid = -1;
    if (!s.busy || s.next >= s.seg.end) return;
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
