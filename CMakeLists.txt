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

# Sanitizer builds (scripts/test_sanitizers.sh, each in its own build folder):
#   address: ASan + UBSan, any undefined behaviour stops the program;
#   thread:  TSan (listener threads, the estimate queue).
# libFuzzer targets in fuzz/ (LEGWHEEL_FUZZ, clang only): the address build plus coverage
# (-fsanitize=fuzzer-no-link), so one build folder serves the sanitizer tests and the fuzzers.
# Sanitizer builds leave out what no sanitizer job runs (foxglove_bridge; benchmarks: OFF).
set(LEGWHEEL_SANITIZE "" CACHE STRING "Sanitizer build: address (ASan+UBSan), thread (TSan) or empty")
set_property(CACHE LEGWHEEL_SANITIZE PROPERTY STRINGS "" address thread)
option(LEGWHEEL_FUZZ "Build the libFuzzer targets in fuzz/ (clang; implies LEGWHEEL_SANITIZE=address)" OFF)
if(LEGWHEEL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LEGWHEEL_FUZZ needs clang: -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  if(LEGWHEEL_SANITIZE STREQUAL "")
    set(LEGWHEEL_SANITIZE address)
  elseif(NOT LEGWHEEL_SANITIZE STREQUAL "address")
    message(FATAL_ERROR "LEGWHEEL_FUZZ=ON goes with LEGWHEEL_SANITIZE=address (or empty), not ${LEGWHEEL_SANITIZE}")
  endif()
endif()
if(LEGWHEEL_SANITIZE STREQUAL "address")
  set(LEGWHEEL_SANITIZE_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=undefined)
elseif(LEGWHEEL_SANITIZE STREQUAL "thread")
  set(LEGWHEEL_SANITIZE_FLAGS -fsanitize=thread)
elseif(NOT LEGWHEEL_SANITIZE STREQUAL "")
  message(FATAL_ERROR "LEGWHEEL_SANITIZE=${LEGWHEEL_SANITIZE}: expected address, thread or empty")
endif()
if(LEGWHEEL_SANITIZE_FLAGS)
  add_compile_options(${LEGWHEEL_SANITIZE_FLAGS} -fno-omit-frame-pointer)
  add_link_options(${LEGWHEEL_SANITIZE_FLAGS})
endif()
if(LEGWHEEL_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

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
if(LEGWHEEL_WITH_DDS AND NOT LEGWHEEL_SANITIZE)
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
if(LEGWHEEL_BUILD_TESTS OR LEGWHEEL_FUZZ)
  add_subdirectory(fuzz)
endif()
