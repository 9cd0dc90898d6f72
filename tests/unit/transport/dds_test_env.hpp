// Test helper: loopback-only Cyclone config and a domain id unique to this test process, so
// parallel test runs (and other engineers' runs on the same machine) never see each other.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <string>

namespace legwheel::test {

/// Points CYCLONEDDS_URI at the loopback config (once per process).
inline void UseLoopbackDds() {
  static const bool done = [] {
    setenv("CYCLONEDDS_URI", "file://" LEGWHEEL_TEST_CYCLONEDDS_XML, 1);
    return true;
  }();
  (void)done;
}

/// A domain id in [10, 229] derived from the process id and `salt` (one per test).
inline uint32_t UniqueDomainId(uint32_t salt = 0) {
  return 10u + (static_cast<uint32_t>(getpid()) * 31u + salt * 7u) % 220u;
}

}  // namespace legwheel::test
