# Unit tests of legwheel_transport: conversions, validation, statistics, and typed endpoints
# over real Cyclone DDS on loopback (CYCLONEDDS_URI = tests/integration/cyclonedds_loopback.xml,
# a domain id per test process). Never a mocked DDS.
if(NOT LEGWHEEL_WITH_DDS OR NOT TARGET legwheel_transport)
  return()
endif()
file(GLOB TRANSPORT_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(transport_tests ${TRANSPORT_TESTS})
target_link_libraries(transport_tests PRIVATE legwheel_transport_internal GTest::gtest_main)
target_compile_definitions(transport_tests PRIVATE
  LEGWHEEL_TEST_CYCLONEDDS_XML="${CMAKE_CURRENT_SOURCE_DIR}/../../integration/cyclonedds_loopback.xml")
gtest_discover_tests(transport_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "dds")

# Separate executable: it replaces the global operator new to count allocations.
add_executable(transport_alloc_tests alloc/no_alloc_test.cpp)
target_link_libraries(transport_alloc_tests PRIVATE legwheel_transport GTest::gtest_main)
target_compile_definitions(transport_alloc_tests PRIVATE
  LEGWHEEL_TEST_CYCLONEDDS_XML="${CMAKE_CURRENT_SOURCE_DIR}/../../integration/cyclonedds_loopback.xml")
gtest_discover_tests(transport_alloc_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "dds")
