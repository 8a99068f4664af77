// Clean-up on SIGINT, SIGTERM and SIGHUP (see interrupt.hpp, results_dir.hpp).
#include "io/interrupt.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <ctime>

#include "inklearn/host/results_dir.hpp"

namespace inklearn::host {
namespace interrupt {
namespace {

constexpr int kSlots = 64;
constexpr std::size_t kPathBytes = 4096;
constexpr int kMaxDepth = 48;  // folders nested deeper than this are left (results are shallow)

// 0 free, 1 being written, 2 registered.
struct PathSlot {
  std::atomic<int> state{0};
  char path[kPathBytes];
};
PathSlot g_paths[kSlots];
std::atomic<pid_t> g_children[kSlots];
std::atomic<int> g_deferred{0};
std::atomic<int> g_pending{0};
std::atomic<bool> g_installed{false};

static_assert(std::atomic<int>::is_always_lock_free && std::atomic<pid_t>::is_always_lock_free,
              "the signal handler needs lock-free atomics");

// The entries of linux_dirent64 (getdents64(2)); readdir allocates, so the raw system call.
struct Dirent64 {
  ino64_t d_ino;
  off64_t d_off;
  unsigned short d_reclen;
  unsigned char d_type;
  char d_name[1];
};

bool is_dot(const char* name) { return name[0] == '.' && (name[1] == '\0' || (name[1] == '.' && name[2] == '\0')); }

// Removes `name` (in the folder `dirfd`) and everything under it, with system calls only.
void remove_tree_at(int dirfd, const char* name, int depth) {
  if (::unlinkat(dirfd, name, 0) == 0 || errno == ENOENT) return;
  if (depth >= kMaxDepth) return;
  const int fd = ::openat(dirfd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return;
  // Entries are removed while the folder is read, which may skip some: read it again until a
  // pass finds nothing left.
  for (int pass = 0; pass < 16; ++pass) {
    bool removed = false;
    ::lseek(fd, 0, SEEK_SET);
    alignas(8) char buffer[2048];
    for (;;) {
      const long n = ::syscall(SYS_getdents64, fd, buffer, sizeof buffer);
      if (n <= 0) break;
      for (long at = 0; at < n;) {
        const auto* e = reinterpret_cast<const Dirent64*>(buffer + at);
        at += e->d_reclen;
        if (is_dot(e->d_name)) continue;
        if (e->d_type == DT_DIR)
          remove_tree_at(fd, e->d_name, depth + 1);
        else if (::unlinkat(fd, e->d_name, 0) != 0 && errno == EISDIR)
          remove_tree_at(fd, e->d_name, depth + 1);
        removed = true;
      }
    }
    if (!removed) break;
  }
  ::close(fd);
  ::unlinkat(dirfd, name, AT_REMOVEDIR);
}

// Stops the registered children (SIGTERM, up to 3 s each to end on their own, then SIGKILL).
void stop_children() {
  for (auto& c : g_children) {
    const pid_t pid = c.load();
    if (pid > 0) ::kill(pid, SIGTERM);
  }
  for (auto& c : g_children) {
    const pid_t pid = c.load();
    if (pid <= 0) continue;
    for (int waited = 0;; ++waited) {
      const pid_t r = ::waitpid(pid, nullptr, WNOHANG);
      if (r != 0) break;  // ended (or not our child any more)
      if (waited == 300) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, nullptr, 0);
        break;
      }
      const timespec tick{0, 10'000'000};
      ::nanosleep(&tick, nullptr);
    }
  }
}

[[noreturn]] void clean_up_and_exit(int sig) {
  stop_children();
  for (auto& slot : g_paths)
    if (slot.state.load() == 2) remove_tree_at(AT_FDCWD, slot.path, 0);
  ::_exit(128 + sig);
}

void on_signal(int sig) {
  if (g_deferred.load() > 0) {
    g_pending.store(sig);
    return;
  }
  clean_up_and_exit(sig);
}

}  // namespace

int remember_path(const std::filesystem::path& path) {
  const std::string& text = path.native();
  if (text.empty() || text.size() >= kPathBytes) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!g_paths[i].state.compare_exchange_strong(expected, 1)) continue;
    std::memcpy(g_paths[i].path, text.c_str(), text.size() + 1);
    g_paths[i].state.store(2);
    return i;
  }
  return -1;
}

void forget_path(int slot) {
  if (slot >= 0 && slot < kSlots) g_paths[slot].state.store(0);
}

int remember_child(pid_t pid) {
  for (int i = 0; i < kSlots; ++i) {
    pid_t expected = 0;
    if (g_children[i].compare_exchange_strong(expected, pid)) return i;
  }
  return -1;
}

void forget_child(int slot) {
  if (slot >= 0 && slot < kSlots) g_children[slot].store(0);
}

void forget_all() {
  for (auto& slot : g_paths) slot.state.store(0);
  for (auto& c : g_children) c.store(0);
  g_deferred.store(0);
  g_pending.store(0);
}

Deferred::Deferred() { g_deferred.fetch_add(1); }

Deferred::~Deferred() {
  if (g_deferred.fetch_sub(1) != 1) return;
  const int sig = g_pending.exchange(0);
  if (sig != 0) clean_up_and_exit(sig);
}

void install() {
  if (g_installed.exchange(true)) return;
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) sigaddset(&action.sa_mask, sig);  // one clean-up at a time
  action.sa_flags = SA_RESTART;
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction before {};
    // A signal ignored when the program started (nohup, a background job's SIGINT) stays ignored.
    if (::sigaction(sig, nullptr, &before) == 0 && before.sa_handler == SIG_IGN) continue;
    ::sigaction(sig, &action, nullptr);
  }
}

}  // namespace interrupt

void clean_up_on_interrupt() { interrupt::install(); }

}  // namespace inklearn::host
