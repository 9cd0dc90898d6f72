# Unit tests of legwheel_gaits: gait files, planning, schedules, 1 kHz command path.
file(GLOB GAITS_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(gaits_tests ${GAITS_TESTS})
target_link_libraries(gaits_tests PRIVATE legwheel_gaits GTest::gtest_main)
# The closed-loop climb's controller is internal to the library (gaits/src).
target_include_directories(gaits_tests PRIVATE ${PROJECT_SOURCE_DIR}/gaits/src)
target_compile_definitions(gaits_tests PRIVATE LEGWHEEL_TEST_CONFIG_DIR="${LEGWHEEL_CONFIG_DIR}")
gtest_discover_tests(gaits_tests DISCOVERY_TIMEOUT 60)

# The gaits run in the Bullet simulation (climb, transform) and the run summary's warnings.
add_executable(gait_sim_tests sim/moves_sim_test.cpp)
target_link_libraries(gait_sim_tests PRIVATE legwheel_sim GTest::gtest_main)
gtest_discover_tests(gait_sim_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-ClimbRimSim.*"
                     PROPERTIES TIMEOUT 600)
# The rim climb's tests share one 106 s simulated climb (a static in the test file), so they run
# in one process: one ctest entry for the suite instead of one climb per test.
add_test(NAME ClimbRimSim COMMAND gait_sim_tests --gtest_filter=ClimbRimSim.*)
set_tests_properties(ClimbRimSim PROPERTIES TIMEOUT 900)
