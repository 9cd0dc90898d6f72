# What the sanitizer build folders share (included by sanitize_address_fuzz.cmake and
# sanitize_thread.cmake): Debian's clang, -O1 with line tables (a short build, readable
# reports), no benchmarks.
set(CMAKE_C_COMPILER clang CACHE STRING "")
set(CMAKE_CXX_COMPILER clang++ CACHE STRING "")
set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "")
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O1 -gline-tables-only -DNDEBUG" CACHE STRING "")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -gline-tables-only -DNDEBUG" CACHE STRING "")
set(LEGWHEEL_BUILD_BENCH OFF CACHE BOOL "")
