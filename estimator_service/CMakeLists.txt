# legwheel_estimator: simplified dynamics, momentum observer, contact state, contact point.
# Plain C++ (no DDS, no Bullet); used by the service, estimator_replay, tests and benchmarks.
add_library(legwheel_estimator
  src/estimator_config.cpp
  src/dynamics.cpp
  src/observer.cpp
  src/grid_search.cpp
  src/rim_grid_points.cpp
  src/localisation.cpp
  src/attitude_filter.cpp
  src/stop_fallback.cpp
  src/still_window.cpp
  src/adaptation.cpp
  src/ground_plane.cpp
  src/estimator.cpp)
target_include_directories(legwheel_estimator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                              PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(legwheel_estimator PUBLIC legwheel_model legwheel_common Eigen3::Eigen)
set_target_properties(legwheel_estimator PROPERTIES POSITION_INDEPENDENT_CODE ON)

# For the estimator's own unit tests only: the internal headers of src/ (the grid
# search and its candidate sets). Nothing else may link this.
add_library(legwheel_estimator_internal INTERFACE)
target_include_directories(legwheel_estimator_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(legwheel_estimator_internal INTERFACE legwheel_estimator)

# ---- DDS service (owned by the DDS engineer): add the estimator_service executable here. ----
if(LEGWHEEL_WITH_DDS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/service_main.cpp)
  add_executable(estimator_service service_main.cpp)
  target_link_libraries(estimator_service PRIVATE legwheel_estimator legwheel_transport
                        CLI11::CLI11)
  install(TARGETS estimator_service RUNTIME DESTINATION bin)
endif()
# ---- end of the DDS service spot ----

# Offline replay of a recording folder, with the metrics of design/evaluation.md. The
# legwheel_evaluation target is defined in evaluation/ (added by the top-level CMakeLists).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/../evaluation/CMakeLists.txt)
  add_executable(estimator_replay replay_main.cpp)
  target_link_libraries(estimator_replay PRIVATE legwheel_estimator legwheel_evaluation CLI11::CLI11)
  install(TARGETS estimator_replay RUNTIME DESTINATION bin)
endif()
