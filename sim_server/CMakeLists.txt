# legwheel_sim: the Bullet simulation of the full robot (every bar a rigid body, closed loops,
# smooth tyred rims), motors, sensors, ground truth, run summary. sim_server: the executable.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET64 REQUIRED IMPORTED_TARGET bullet-float64)

add_library(legwheel_sim
  src/sim_config.cpp
  src/arc_shape.cpp
  src/planar_point_constraint.cpp
  src/weld_constraint.cpp
  src/theta_stop_constraint.cpp
  src/bullet_world.cpp
  src/solver_schedule.cpp
  src/ground_height.cpp
  src/obstacle_layout.cpp
  src/terrain.cpp
  src/robot_builder.cpp
  src/leg_builder.cpp
  src/robot_parts.cpp
  src/motors.cpp
  src/sensors.cpp
  src/ground_truth.cpp
  src/simulation.cpp
  src/sim_runner.cpp
  src/run_summary.cpp
  src/command_variation.cpp)
target_include_directories(legwheel_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(legwheel_sim PUBLIC legwheel_model legwheel_gaits PRIVATE PkgConfig::BULLET64)
target_compile_definitions(legwheel_sim PRIVATE BT_USE_DOUBLE_PRECISION)
target_compile_options(legwheel_sim PRIVATE -O3)

add_executable(sim_server main.cpp)
target_link_libraries(sim_server PRIVATE legwheel_sim CLI11::CLI11)
install(TARGETS sim_server RUNTIME DESTINATION bin)
# DDS clock modes: SimLoop/SimBridge from legwheel_transport (built whenever LEGWHEEL_WITH_DDS
# is on; the top-level CMakeLists.txt adds transport/ before sim_server/).
if(LEGWHEEL_WITH_DDS)
  target_link_libraries(sim_server PRIVATE legwheel_transport)
  target_compile_definitions(sim_server PRIVATE LEGWHEEL_WITH_DDS)
endif()
