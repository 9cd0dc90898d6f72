# Initial cache of the TSan build folder (build-tsan), read with
# `cmake -C cmake/sanitize_thread.cmake` by scripts/test_sanitizers.sh thread: the transport and
# service tests (listener threads, the estimate queue). No simulator (no Bullet), no
# benchmarks, no foxglove_bridge; -O1 with line tables.
set(CMAKE_C_COMPILER clang CACHE STRING "")
set(CMAKE_CXX_COMPILER clang++ CACHE STRING "")
set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "")
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O1 -gline-tables-only -DNDEBUG" CACHE STRING "")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -gline-tables-only -DNDEBUG" CACHE STRING "")
set(LEGWHEEL_SANITIZE thread CACHE STRING "")
set(LEGWHEEL_WITH_SIM OFF CACHE BOOL "")
set(LEGWHEEL_BUILD_BENCH OFF CACHE BOOL "")
