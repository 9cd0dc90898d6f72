find_package(GTest REQUIRED)
include(GoogleTest)

# Unit tests: one executable per library, sources mirror the library folders.
file(GLOB MODEL_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/model/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/unit/common/*.cpp)
add_executable(model_tests ${MODEL_TESTS})
target_link_libraries(model_tests PRIVATE legwheel_model GTest::gtest_main)
target_compile_definitions(model_tests PRIVATE LEGWHEEL_TEST_CONFIG_DIR="${LEGWHEEL_CONFIG_DIR}")
gtest_discover_tests(model_tests DISCOVERY_TIMEOUT 60)

# Further test folders add themselves when their libraries exist.
foreach(sub estimator sim gaits transport evaluation)
  if(TARGET legwheel_${sub} AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${sub}/CMakeLists.txt)
    add_subdirectory(unit/${sub})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt)
  add_subdirectory(integration)
endif()
if(TARGET legwheel_estimator AND TARGET legwheel_sim)
  add_subdirectory(config_docs)
endif()
