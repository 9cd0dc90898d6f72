# legwheel_common: plain types, config loading, logging, CSV recordings, the sample validator.
# No Bullet, no DDS.
add_library(legwheel_common
  src/config_reader.cpp
  src/data_dirs.cpp
  src/logging.cpp
  src/recording.cpp
  src/leg_points_recording.cpp
  src/sample_validation.cpp)
target_include_directories(legwheel_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(legwheel_common PUBLIC yaml-cpp spdlog::spdlog)
set_target_properties(legwheel_common PROPERTIES POSITION_INDEPENDENT_CODE ON)
