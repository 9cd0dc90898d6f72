# Initial cache of the ASan + UBSan + libFuzzer build folder (build-san), read with
# `cmake -C cmake/sanitize_address_fuzz.cmake`. One clang build serves both
# scripts/test_sanitizers.sh address (unit and DDS integration tests under ASan + UBSan,
# -fno-sanitize-recover=undefined) and scripts/fuzz.sh (the fuzz_<target> executables): every
# object carries ASan + UBSan and libFuzzer's coverage (-fsanitize=fuzzer-no-link; in the test
# programs its hooks do nothing). -O1 with line tables keeps the build short and the reports
# readable. No benchmarks, no foxglove_bridge (root CMakeLists.txt).
set(CMAKE_C_COMPILER clang CACHE STRING "")
set(CMAKE_CXX_COMPILER clang++ CACHE STRING "")
set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "")
set(CMAKE_C_FLAGS_RELWITHDEBINFO "-O1 -gline-tables-only -DNDEBUG" CACHE STRING "")
set(CMAKE_CXX_FLAGS_RELWITHDEBINFO "-O1 -gline-tables-only -DNDEBUG" CACHE STRING "")
set(LEGWHEEL_SANITIZE address CACHE STRING "")
set(LEGWHEEL_FUZZ ON CACHE BOOL "")
set(LEGWHEEL_BUILD_BENCH OFF CACHE BOOL "")
