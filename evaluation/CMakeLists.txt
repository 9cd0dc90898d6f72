# legwheel_evaluation: contact-estimation metrics of design/evaluation.md (accuracy, precision,
# recall, event delays, contact point RMS, compute time), reused by estimator_replay and the
# report generator.
add_library(legwheel_evaluation src/metrics.cpp src/controller_view.cpp)
target_include_directories(legwheel_evaluation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(legwheel_evaluation PUBLIC legwheel_common)
set_target_properties(legwheel_evaluation PROPERTIES POSITION_INDEPENDENT_CODE ON)

# estimate_score: scores the estimates a simulator received over DDS (answered samples, and the
# controller's view of every sample), with coverage; reads the run's summary.json (nlohmann-json).
find_package(nlohmann_json 3 QUIET)
if(TARGET CLI11::CLI11 AND nlohmann_json_FOUND)
  add_executable(estimate_score src/score_main.cpp)
  target_link_libraries(estimate_score PRIVATE legwheel_evaluation CLI11::CLI11
    nlohmann_json::nlohmann_json)
  install(TARGETS estimate_score RUNTIME DESTINATION bin)
endif()
