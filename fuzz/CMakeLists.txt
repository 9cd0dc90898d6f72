# Fuzz targets (targets/*.cpp, one function per input path) built two ways:
# - with the tests (also in the fuzz build): fuzz_regression_tests runs every target over its seed corpus
#   (corpus/<target>/) and its saved crash inputs (regressions/<target>/);
# - LEGWHEEL_FUZZ=ON (clang): one libFuzzer executable per target, fuzz_<target>
#   (scripts/fuzz.sh builds and runs them).
# The sim config loader is compiled in directly, so the fuzz build needs no Bullet.
set(FUZZ_CONFIG_SOURCES targets/config_targets.cpp targets/recording_target.cpp
    ${CMAKE_SOURCE_DIR}/sim_server/src/sim_config.cpp)
add_library(legwheel_fuzz_targets STATIC ${FUZZ_CONFIG_SOURCES})
target_include_directories(legwheel_fuzz_targets PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
  PRIVATE ${CMAKE_SOURCE_DIR}/sim_server/include)
target_link_libraries(legwheel_fuzz_targets PUBLIC legwheel_estimator legwheel_gaits legwheel_common)
set(FUZZ_TARGETS robot_config:FuzzRobotConfig sim_config:FuzzSimConfig
    estimator_config:FuzzEstimatorConfig gait_config:FuzzGaitConfig recording:FuzzRecording)
if(TARGET legwheel_transport)
  target_sources(legwheel_fuzz_targets PRIVATE targets/dds_sample_target.cpp)
  target_link_libraries(legwheel_fuzz_targets PUBLIC legwheel_transport_internal)
  target_compile_definitions(legwheel_fuzz_targets PUBLIC LEGWHEEL_FUZZ_WITH_DDS)
  list(APPEND FUZZ_TARGETS dds_sample:FuzzDdsSample)
endif()

if(LEGWHEEL_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(fuzz_regression_tests regression_test.cpp)
  target_link_libraries(fuzz_regression_tests PRIVATE legwheel_fuzz_targets GTest::gtest_main)
  target_compile_definitions(fuzz_regression_tests PRIVATE
    LEGWHEEL_FUZZ_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  gtest_discover_tests(fuzz_regression_tests DISCOVERY_TIMEOUT 60)
endif()

if(LEGWHEEL_FUZZ)
  foreach(entry ${FUZZ_TARGETS})
    string(REPLACE ":" ";" parts ${entry})
    list(GET parts 0 name)
    list(GET parts 1 function)
    add_executable(fuzz_${name} libfuzzer_main.cpp)
    target_link_libraries(fuzz_${name} PRIVATE legwheel_fuzz_targets)
    target_compile_definitions(fuzz_${name} PRIVATE LEGWHEEL_FUZZ_FUNCTION=${function})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
