// LockProcessMemory, each case in a forked child so the test process itself stays unlocked:
// once locked, a page mapped afterwards is resident before it is touched; without the right to
// lock, nothing is locked and the reason names what is missing.
#include "legwheel/transport/memory_lock.hpp"

#include <gtest/gtest.h>
#include <linux/capability.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define LEGWHEEL_TEST_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define LEGWHEEL_TEST_SANITIZER 1
#endif
#endif

namespace legwheel::transport {
namespace {

// Runs `child` in a forked process; returns its exit code (the child's verdict).
template <typename F>
int InChild(F child) {
  const pid_t pid = fork();
  if (pid == 0) _exit(child());
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 100;
}

// Pages of a fresh 64 KiB anonymous mapping that are resident before any is touched.
int ResidentPagesOfFreshMapping() {
  const size_t page = static_cast<size_t>(sysconf(_SC_PAGESIZE));
  const size_t bytes = 16 * page;
  void* p = mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED) return -1;
  unsigned char vec[16] = {};
  int resident = 0;
  if (mincore(p, bytes, vec) == 0) {
    for (unsigned char v : vec) resident += v & 1;
  }
  munmap(p, bytes);
  return resident;
}

// Drops CAP_IPC_LOCK from the calling process's effective set (no-op if it lacks it).
bool DropCapIpcLock() {
  __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
  __user_cap_data_struct data[2] = {};
  if (syscall(SYS_capget, &header, data) != 0) return false;
  data[CAP_IPC_LOCK / 32].effective &= ~(1u << (CAP_IPC_LOCK % 32));
  return syscall(SYS_capset, &header, data) == 0;
}

TEST(MemoryLock, PagesMappedAfterTheLockAreResidentBeforeTheyAreTouched) {
#ifdef LEGWHEEL_TEST_SANITIZER
  GTEST_SKIP() << "sanitizer build: LockProcessMemory refuses by design";
#endif
  if (InChild([] { return ResidentPagesOfFreshMapping() == 0 ? 0 : 1; }) != 0) {
    GTEST_SKIP() << "this kernel populates fresh mappings anyway; nothing to tell apart";
  }
  const int rc = InChild([] {
    const MemoryLockResult r = LockProcessMemory();
    if (!r.applied) return 2;  // not allowed here: reported below
    return ResidentPagesOfFreshMapping() == 16 ? 0 : 1;
  });
  if (rc == 2) GTEST_SKIP() << "locking memory is not allowed for this process";
  EXPECT_EQ(rc, 0) << "a mapping made after the lock was not resident in full";
}

TEST(MemoryLock, WithoutTheRightToLockNothingIsLockedAndTheReasonSaysWhatIsMissing) {
  const int rc = InChild([] {
    rlimit small{64 * 1024, 64 * 1024};
    if (setrlimit(RLIMIT_MEMLOCK, &small) != 0 || !DropCapIpcLock()) return 3;
    const MemoryLockResult r = LockProcessMemory();
    if (r.applied) return 1;
#ifdef LEGWHEEL_TEST_SANITIZER
    if (r.reason.find("sanitizer") == std::string::npos) return 4;
#else
    if (r.reason.find("CAP_IPC_LOCK") == std::string::npos) return 4;
#endif
    // Nothing was locked: a fresh mapping is not populated.
    return ResidentPagesOfFreshMapping() == 0 ? 0 : 5;
  });
  if (rc == 3) GTEST_SKIP() << "cannot lower RLIMIT_MEMLOCK or drop CAP_IPC_LOCK here";
  EXPECT_EQ(rc, 0) << "exit code " << rc
                   << ": 1 locked anyway, 4 reason does not name the need, 5 pages locked";
}

}  // namespace
}  // namespace legwheel::transport
