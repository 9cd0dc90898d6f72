#include "legwheel/transport/realtime_priority.hpp"

#include <pthread.h>
#include <sched.h>

#include <cerrno>
#include <cstring>

namespace legwheel::transport {

PriorityResult SetThreadRealtimePriority(int priority) {
  PriorityResult r;
  if (priority < 1 || priority > 99) {
    r.reason = "priority " + std::to_string(priority) + " outside [1, 99]";
    return r;
  }
  sched_param param{};
  param.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (rc == 0) {
    r.applied = true;
    return r;
  }
  r.reason = std::string(std::strerror(rc)) +
             (rc == EPERM ? ": SCHED_FIFO needs root, CAP_SYS_NICE or RLIMIT_RTPRIO >= " +
                                std::to_string(priority) + " (in a container: --cap-add SYS_NICE)"
                          : "");
  return r;
}

}  // namespace legwheel::transport
