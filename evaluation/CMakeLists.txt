# legwheel_evaluation: contact-estimation metrics of design/evaluation.md (accuracy, precision,
# recall, event delays, contact point RMS, compute time), reused by estimator_replay and the
# report generator.
add_library(legwheel_evaluation src/metrics.cpp)
target_include_directories(legwheel_evaluation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(legwheel_evaluation PUBLIC legwheel_common)
set_target_properties(legwheel_evaluation PROPERTIES POSITION_INDEPENDENT_CODE ON)
