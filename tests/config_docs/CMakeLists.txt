# config_docs: the generated config reference docs/config.md (and a load benchmark), with the
# test that fails while docs/config.md is stale. Regenerate:
#   build/tests/config_docs/config_docs > docs/config.md
add_executable(config_docs config_docs.cpp)
target_link_libraries(config_docs PRIVATE legwheel_estimator legwheel_sim legwheel_gaits)
add_test(NAME config_docs_up_to_date
         COMMAND config_docs --check ${CMAKE_SOURCE_DIR}/docs/config.md)
# model_info on bad robot paths: a clear message and exit code 2, never an abort.
add_test(NAME model_info_refuses_directory_robot_path
         COMMAND sh -c "$<TARGET_FILE:model_info> --robot ${CMAKE_SOURCE_DIR}/config; test $? -eq 2")
