# Initial cache of the TSan build folder (build-tsan), read with
# `cmake -C cmake/sanitize_thread.cmake` by scripts/test_sanitizers.sh thread: the transport and
# service tests (listener threads, the estimate queue). No simulator (no Bullet), no
# benchmarks, no foxglove_bridge.
include(${CMAKE_CURRENT_LIST_DIR}/sanitize_common.cmake)
set(LEGWHEEL_SANITIZE thread CACHE STRING "")
set(LEGWHEEL_WITH_SIM OFF CACHE BOOL "")
