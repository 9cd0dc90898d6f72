cmake_minimum_required(VERSION 3.22)
project(legwheel_contact VERSION 0.1.0 LANGUAGES C CXX)

# Release by default: the 1 kHz paths and the physics are benchmarked in this build.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# ccache (installed by scripts/setup.sh) makes rebuilds and fresh clones cheap.
find_program(LEGWHEEL_CCACHE ccache)
if(LEGWHEEL_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${LEGWHEEL_CCACHE})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${LEGWHEEL_CCACHE})
endif()

option(LEGWHEEL_BUILD_TESTS "Build unit and integration tests" ON)
option(LEGWHEEL_BUILD_BENCH "Build benchmarks" ON)
option(LEGWHEEL_WITH_SIM "Build the Bullet simulation (sim_server)" ON)
option(LEGWHEEL_WITH_DDS "Build the DDS transport and the two services" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wno-unused-parameter)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG QUIET)
if(NOT TARGET CLI11::CLI11)
  # Debian's libcli11-dev is header-only; make a target for it.
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${CLI11_INCLUDE_DIR})
endif()

# Where the default robot description and configs live, for tools and tests.
set(LEGWHEEL_CONFIG_DIR ${CMAKE_SOURCE_DIR}/config)

add_subdirectory(common)
add_subdirectory(model)
add_subdirectory(tools)
# Order matters: later folders test for the targets of earlier ones.
set(LEGWHEEL_DIRS)
if(LEGWHEEL_WITH_DDS)
  list(APPEND LEGWHEEL_DIRS idl transport)
endif()
list(APPEND LEGWHEEL_DIRS estimator_service evaluation gaits)
if(LEGWHEEL_WITH_SIM)
  list(APPEND LEGWHEEL_DIRS sim_server)
endif()
if(LEGWHEEL_WITH_DDS)
  list(APPEND LEGWHEEL_DIRS foxglove_bridge)  # the live Foxglove WebSocket bridge
endif()
foreach(dir ${LEGWHEEL_DIRS})
  if(EXISTS ${CMAKE_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# `cmake --install build --prefix P`: the executables in P/bin, the shipped config and gait
# files in P/share/legwheel/{config,gaits}, where the installed executables look first
# (after $LEGWHEEL_CONFIG_DIR / $LEGWHEEL_GAIT_DIR; common/include/legwheel/data_dirs.hpp).
install(DIRECTORY config/ DESTINATION share/legwheel/config
        FILES_MATCHING PATTERN "*.yaml" PATTERN "*.xml")
install(DIRECTORY gaits/data/ DESTINATION share/legwheel/gaits FILES_MATCHING PATTERN "*.yaml")

if(LEGWHEEL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LEGWHEEL_BUILD_BENCH AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
