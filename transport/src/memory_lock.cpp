#include "legwheel/transport/memory_lock.hpp"

#include <pthread.h>
#include <sys/mman.h>
#include <sys/resource.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define LEGWHEEL_SANITIZER_BUILD 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define LEGWHEEL_SANITIZER_BUILD 1
#endif
#endif

namespace legwheel::transport {
namespace {

constexpr int kCapIpcLock = 14;  // linux/capability.h

// True when the process's effective capabilities (/proc/self/status CapEff) hold CAP_IPC_LOCK.
bool HasCapIpcLock() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line)) {
    if (line.rfind("CapEff:", 0) != 0) continue;
    std::istringstream hex(line.substr(7));
    unsigned long long caps = 0;
    hex >> std::hex >> caps;
    return ((caps >> kCapIpcLock) & 1ull) != 0;
  }
  return false;
}

}  // namespace

MemoryLockResult LockProcessMemory() {
  MemoryLockResult r;
#ifdef LEGWHEEL_SANITIZER_BUILD
  r.reason = "sanitizer build (its shadow memory cannot be locked)";
  return r;
#endif
  rlimit limit{};
  const bool unlimited = getrlimit(RLIMIT_MEMLOCK, &limit) == 0 && limit.rlim_cur == RLIM_INFINITY;
  if (!unlimited && !HasCapIpcLock()) {
    // With MCL_FUTURE under a finite limit, a later mmap or malloc would fail instead.
    r.reason =
        "needs CAP_IPC_LOCK or an unlimited RLIMIT_MEMLOCK (ulimit -l unlimited; in a "
        "container: --cap-add IPC_LOCK)";
    return r;
  }
  pthread_attr_t attr;
  if (pthread_attr_init(&attr) == 0) {
    pthread_attr_setstacksize(&attr, kLockedThreadStackBytes);
    pthread_setattr_default_np(&attr);
    pthread_attr_destroy(&attr);
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    r.reason = std::string("mlockall: ") + std::strerror(errno);
    return r;
  }
  r.applied = true;
  return r;
}

}  // namespace legwheel::transport
