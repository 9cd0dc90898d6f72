# Unit tests of legwheel_estimator. The no-allocation test has its own executable because it
# replaces the global operator new / malloc.
file(GLOB ESTIMATOR_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(estimator_tests ${ESTIMATOR_TESTS})
target_link_libraries(estimator_tests PRIVATE legwheel_estimator_internal GTest::gtest_main)
target_compile_definitions(estimator_tests PRIVATE LEGWHEEL_TEST_CONFIG_DIR="${LEGWHEEL_CONFIG_DIR}")
gtest_discover_tests(estimator_tests DISCOVERY_TIMEOUT 60)

add_executable(estimator_alloc_tests alloc_check.cpp)
target_link_libraries(estimator_alloc_tests PRIVATE legwheel_estimator GTest::gtest_main)
target_compile_definitions(estimator_alloc_tests PRIVATE LEGWHEEL_TEST_CONFIG_DIR="${LEGWHEEL_CONFIG_DIR}")
gtest_discover_tests(estimator_alloc_tests DISCOVERY_TIMEOUT 60)
