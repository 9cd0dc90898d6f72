# Initial cache of the ASan + UBSan + libFuzzer build folder (build-san), read with
# `cmake -C cmake/sanitize_address_fuzz.cmake`. One clang build serves both
# scripts/test_sanitizers.sh address (unit and DDS integration tests under ASan + UBSan,
# -fno-sanitize-recover=undefined) and scripts/fuzz.sh (the fuzz_<target> executables): every
# object carries ASan + UBSan and libFuzzer's coverage (-fsanitize=fuzzer-no-link; in the test
# programs its hooks do nothing). No benchmarks, no foxglove_bridge (root CMakeLists.txt).
include(${CMAKE_CURRENT_LIST_DIR}/sanitize_common.cmake)
set(LEGWHEEL_SANITIZE address CACHE STRING "")
set(LEGWHEEL_FUZZ ON CACHE BOOL "")
