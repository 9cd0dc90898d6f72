# Integration tests: separate processes over real Cyclone DDS on loopback only
# (cyclonedds_loopback.xml; every test uses its own domain id). Add a test file by dropping a
# *_test.cpp here: each becomes its own gtest executable. Helpers (*.hpp) are shared.
if(NOT LEGWHEEL_WITH_DDS OR NOT TARGET legwheel_transport)
  return()
endif()
set(LEGWHEEL_LOOPBACK_XML ${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds_loopback.xml)

# A stand-alone end of the link (sim or echo role), for the wire check and latency baselines.
add_executable(dds_peer dds_peer.cpp)
target_link_libraries(dds_peer PRIVATE legwheel_transport_internal CLI11::CLI11)

# Tests that need the estimator_service process and the estimator library; those that also need
# the sim_server executable.
set(SERVICE_TESTS dds_service_test.cpp sim_server_dds_test.cpp)
set(SIM_TESTS sim_server_dds_test.cpp)

file(GLOB INTEGRATION_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${INTEGRATION_TESTS})
  get_filename_component(name ${src} NAME_WE)
  get_filename_component(base ${src} NAME)
  if(base IN_LIST SERVICE_TESTS AND NOT TARGET estimator_service)
    continue()
  endif()
  if(base IN_LIST SIM_TESTS AND NOT TARGET sim_server)
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE legwheel_transport legwheel_model GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    LEGWHEEL_TEST_CONFIG_DIR="${LEGWHEEL_CONFIG_DIR}"
    LEGWHEEL_TEST_CYCLONEDDS_XML="${LEGWHEEL_LOOPBACK_XML}")
  if(base IN_LIST SERVICE_TESTS)
    target_link_libraries(${name} PRIVATE legwheel_estimator)
    target_compile_definitions(${name} PRIVATE
      ESTIMATOR_SERVICE_PATH="$<TARGET_FILE:estimator_service>")
    add_dependencies(${name} estimator_service)
    if(TARGET sim_server)  # record the 5 s trot with the real simulator
      target_compile_definitions(${name} PRIVATE SIM_SERVER_PATH="$<TARGET_FILE:sim_server>")
      add_dependencies(${name} sim_server)
    endif()
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS dds
                       TIMEOUT 120)
endforeach()

# Wire check with an independent implementation of RTPS decoding (tshark's dissector): the
# topic and type names on the wire are the ROS 2 ones. Skipped when tshark is missing.
add_test(NAME dds_wire_names_tshark
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/wire_check.sh $<TARGET_FILE:dds_peer> ${LEGWHEEL_LOOPBACK_XML})
set_tests_properties(dds_wire_names_tshark PROPERTIES LABELS dds SKIP_RETURN_CODE 77
  TIMEOUT 60)
