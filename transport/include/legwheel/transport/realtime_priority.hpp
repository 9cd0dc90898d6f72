// Realtime scheduling for the processes of the loop (SCHED_FIFO), as on a robot, where the
// estimator and the simulation's clock must not wait behind other work for a CPU.
#pragma once

#include <string>

namespace legwheel::transport {

/// What became of a request for realtime priority.
struct PriorityResult {
  bool applied = false;  ///< the calling thread now runs SCHED_FIFO at the requested priority
  std::string reason;    ///< why not (empty when applied)
};

/// Needs priority in [1, 99]. Sets SCHED_FIFO at that priority for the calling thread; threads
/// it creates afterwards (Cyclone's receive and delivery threads, when called before the
/// participant exists) inherit it. Returns applied = false with the reason when the system
/// does not allow it (needs root, CAP_SYS_NICE or an RLIMIT_RTPRIO of at least the priority)
/// or the priority is out of range; the thread then keeps its normal scheduling.
PriorityResult SetThreadRealtimePriority(int priority);

}  // namespace legwheel::transport
