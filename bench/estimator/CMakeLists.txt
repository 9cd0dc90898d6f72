# estimator_bench: the full per-sample step and the localisation alone, 1-4 stance legs,
# fast search and brute force. Needs Google Benchmark (find_package in bench/CMakeLists.txt).
if(TARGET benchmark::benchmark)
  add_executable(estimator_bench estimator_bench.cpp)
  target_link_libraries(estimator_bench PRIVATE legwheel_estimator benchmark::benchmark)
  target_include_directories(estimator_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../tests/unit/estimator)
  target_compile_definitions(estimator_bench PRIVATE LEGWHEEL_TEST_CONFIG_DIR="${LEGWHEEL_CONFIG_DIR}")
endif()

# detector_tune: offline tuning of the contact-state detectors over recordings (no Benchmark).
if(TARGET legwheel_evaluation)
  add_executable(detector_tune detector_tune.cpp)
  target_link_libraries(detector_tune PRIVATE legwheel_estimator legwheel_evaluation)
endif()

# Its command line is range-checked like every other program's (one test per refused value).
if(TARGET detector_tune AND LEGWHEEL_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(detector_tune_cli_test detector_tune_cli_test.cpp)
  target_link_libraries(detector_tune_cli_test PRIVATE GTest::gtest_main)
  target_include_directories(detector_tune_cli_test PRIVATE
    ${CMAKE_SOURCE_DIR}/tests/integration)
  target_compile_definitions(detector_tune_cli_test PRIVATE
    DETECTOR_TUNE_PATH="$<TARGET_FILE:detector_tune>" LEGWHEEL_FUZZ_DIR="${CMAKE_SOURCE_DIR}/fuzz")
  add_dependencies(detector_tune_cli_test detector_tune)
  gtest_discover_tests(detector_tune_cli_test DISCOVERY_TIMEOUT 60 PROPERTIES LABELS integration)
endif()
