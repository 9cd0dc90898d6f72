// Locking the process's memory in RAM, as a realtime process on a robot does: every page is
// faulted in when it is mapped and never paged out, so the 1 kHz path takes no page fault, and
// the resident size is the size of what is mapped rather than of which pages happen to have
// been touched (Cyclone's receive buffers, filled a datagram at a time, otherwise make the RSS
// creep up and fall back for minutes; transport/README.md, "Memory").
#pragma once

#include <cstddef>
#include <string>

namespace legwheel::transport {

/// What became of a request to lock the process's memory.
struct MemoryLockResult {
  bool applied = false;  ///< all pages, present and future, are locked in RAM
  std::string reason;    ///< why not (empty when applied)
};

/// Thread stacks created after LockProcessMemory (Cyclone's threads and ours), bytes: each one
/// is resident in full once memory is locked, so not glibc's 8 MiB default.
constexpr std::size_t kLockedThreadStackBytes = 1024 * 1024;

/// Call at the start of main(), before any thread or DDS entity exists. Sets the default stack
/// of threads created afterwards to kLockedThreadStackBytes and locks all present and future
/// pages (mlockall, MCL_CURRENT | MCL_FUTURE). Returns applied = false with the reason, and
/// changes nothing, when locking could later make an allocation fail or is not allowed: the
/// process needs CAP_IPC_LOCK (root has it outside containers) or an unlimited RLIMIT_MEMLOCK,
/// and sanitizer builds are refused (their shadow memory cannot be locked).
MemoryLockResult LockProcessMemory();

}  // namespace legwheel::transport
