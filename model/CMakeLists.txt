# legwheel_model: the leg-wheel linkage (kinematics, rim geometry, Jacobians, IK, mass
# properties, polynomial fits). No Bullet, no DDS.
add_library(legwheel_model
  src/robot_description.cpp
  src/linkage.cpp
  src/rim.cpp
  src/leg_ik.cpp
  src/mass_properties.cpp)
target_include_directories(legwheel_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(legwheel_model PUBLIC legwheel_common Eigen3::Eigen)
target_compile_definitions(legwheel_model PRIVATE
  LEGWHEEL_DEFAULT_CONFIG_DIR="${LEGWHEEL_CONFIG_DIR}")
set_target_properties(legwheel_model PROPERTIES POSITION_INDEPENDENT_CODE ON)
