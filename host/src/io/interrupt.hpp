#pragma once
// What an interrupted program (SIGINT, SIGTERM, SIGHUP) removes before it ends: the temporary
// folders and files registered here, and the worker processes registered here are stopped first
// (so that they remove theirs). The handlers (clean_up_on_interrupt in results_dir.hpp) only use
// async-signal-safe system calls on these fixed tables of atomics: no allocation, no locks.
#include <sys/types.h>

#include <filesystem>

namespace inklearn::host::interrupt {

/// Registers a temporary folder or file (an absolute path) to remove on an interrupt.
/// \return its slot for forget(), or -1 when the table is full (it is then not removed).
int remember_path(const std::filesystem::path& path);
/// Unregisters a path (slot -1: nothing).
void forget_path(int slot);

/// Registers a child process to stop with SIGTERM (and wait for) on an interrupt.
int remember_child(pid_t pid);
void forget_child(int slot);

/// In a forked child: the paths and children registered by the parent are not its own.
void forget_all();

/// While one lives, an interrupt waits: it is handled when the last one ends (around renames
/// that must not be cut in half).
class Deferred {
 public:
  Deferred();
  ~Deferred();
  Deferred(const Deferred&) = delete;
  Deferred& operator=(const Deferred&) = delete;
};

/// Installs the handlers (idempotent).
void install();

}  // namespace inklearn::host::interrupt
