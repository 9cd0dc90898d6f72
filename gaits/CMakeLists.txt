# legwheel_gaits: command sources (fixed pose, gaits as data -> motor position commands via IK).
add_library(legwheel_gaits src/attitude_feedback.cpp src/command_source.cpp src/gait.cpp src/gait_file.cpp src/gait_plan.cpp src/load_feedback.cpp
  src/climb_plan.cpp src/climb_feedback.cpp src/rim_on_edge.cpp src/rim_climb_plan.cpp src/transform_plan.cpp src/wheel_lift_plan.cpp)
target_include_directories(legwheel_gaits PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(legwheel_gaits PUBLIC legwheel_model)
target_compile_definitions(legwheel_gaits PRIVATE LEGWHEEL_GAIT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
