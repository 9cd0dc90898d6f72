# Integration tests: whole processes and real middleware. Every *_test.cpp in this folder becomes
# its own gtest executable named after the file, linked with GTest and legwheel_model; tests that
# need more list themselves below (or add target_link_libraries(<name> ...) after the loop).
# DDS tests run over Cyclone DDS on loopback only (cyclonedds_loopback.xml), each with its own
# domain id; they carry the ctest label "dds".
set(LEGWHEEL_LOOPBACK_XML ${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds_loopback.xml)
set(HAVE_DDS OFF)
if(LEGWHEEL_WITH_DDS AND TARGET legwheel_transport)
  set(HAVE_DDS ON)
endif()

# DDS tests: need legwheel_transport and the estimator_service process (+ the estimator library
# for the offline replay); SIM_TESTS also the sim_server executable.
set(DDS_TESTS dds_service_test.cpp sim_server_dds_test.cpp)
set(SIM_TESTS sim_server_dds_test.cpp)
# Tests that start sim_server, estimator_replay and model_info (command-line checks, recordings).
set(PROCESS_TESTS cli_checks_test.cpp recording_survival_test.cpp)

file(GLOB INTEGRATION_TESTS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
foreach(src ${INTEGRATION_TESTS})
  get_filename_component(name ${src} NAME_WE)
  get_filename_component(base ${src} NAME)
  if(base IN_LIST DDS_TESTS AND NOT (HAVE_DDS AND TARGET estimator_service))
    continue()
  endif()
  if(base IN_LIST SIM_TESTS AND NOT TARGET sim_server)
    continue()
  endif()
  if(base IN_LIST PROCESS_TESTS AND NOT (TARGET sim_server AND TARGET estimator_replay))
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE legwheel_model GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE LEGWHEEL_TEST_CONFIG_DIR="${LEGWHEEL_CONFIG_DIR}")
  set(labels integration)
  if(base IN_LIST DDS_TESTS)
    set(labels dds)
    target_link_libraries(${name} PRIVATE legwheel_transport legwheel_estimator)
    target_compile_definitions(${name} PRIVATE
      LEGWHEEL_TEST_CYCLONEDDS_XML="${LEGWHEEL_LOOPBACK_XML}"
      ESTIMATOR_SERVICE_PATH="$<TARGET_FILE:estimator_service>")
    add_dependencies(${name} estimator_service)
    if(TARGET sim_server)  # sim_server records the 5 s trot / is the process under test
      target_compile_definitions(${name} PRIVATE SIM_SERVER_PATH="$<TARGET_FILE:sim_server>")
      add_dependencies(${name} sim_server)
    endif()
  endif()
  if(base IN_LIST PROCESS_TESTS)
    target_compile_definitions(${name} PRIVATE SIM_SERVER_PATH="$<TARGET_FILE:sim_server>"
      ESTIMATOR_REPLAY_PATH="$<TARGET_FILE:estimator_replay>"
      MODEL_INFO_PATH="$<TARGET_FILE:model_info>")
    add_dependencies(${name} sim_server estimator_replay model_info)
    if(TARGET estimator_service)
      target_compile_definitions(${name} PRIVATE LEGWHEEL_TEST_WITH_DDS
        ESTIMATOR_SERVICE_PATH="$<TARGET_FILE:estimator_service>")
      add_dependencies(${name} estimator_service)
    endif()
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${labels} TIMEOUT 300)
endforeach()

if(HAVE_DDS)
  # A stand-alone end of the link (sim or echo role), for the wire check and latency baselines.
  add_executable(dds_peer dds_peer.cpp)
  target_link_libraries(dds_peer PRIVATE legwheel_transport_internal CLI11::CLI11)

  # Delay, jitter, loss and outages between two network namespaces (TUN devices), for the
  # impairment harness scripts/net/impair_matrix.py (this kernel has no netem).
  add_executable(link_emulator link_emulator.cpp)
  target_link_libraries(link_emulator PRIVATE CLI11::CLI11)

  # Wire check with an independent RTPS decoder (tshark's dissector): topic and type names on
  # the wire are the ROS 2 ones, and an independent CDR decoder reads the standard payloads.
  # Skipped (exit 77) when tshark is missing or cannot capture.
  add_test(NAME dds_wire_names_tshark
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/wire_check.sh $<TARGET_FILE:dds_peer> ${LEGWHEEL_LOOPBACK_XML})
  set_tests_properties(dds_wire_names_tshark PROPERTIES LABELS dds SKIP_RETURN_CODE 77 TIMEOUT 120)

  # Interop with a second DDS implementation (Fast DDS from Debian, ROS 2's default middleware):
  # a Fast DDS subscriber of rt/<ns>/imu must match our Cyclone writer and decode the samples.
  find_package(fastrtps QUIET)
  if(fastrtps_FOUND)
    add_executable(fastdds_imu_sub fastdds_imu_sub.cpp)
    target_link_libraries(fastdds_imu_sub PRIVATE fastrtps fastcdr)
    target_compile_options(fastdds_imu_sub PRIVATE -Wno-deprecated-declarations)
    add_test(NAME dds_fastdds_interop
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fastdds_interop.sh $<TARGET_FILE:fastdds_imu_sub>
              $<TARGET_FILE:dds_peer> ${LEGWHEEL_LOOPBACK_XML})
    set_tests_properties(dds_fastdds_interop PROPERTIES LABELS dds TIMEOUT 60)
  endif()
endif()

# The main job end to end: scripts/evaluate runs a short trot over DDS and writes the report.
if(HAVE_DDS AND TARGET sim_server AND TARGET estimator_service AND TARGET estimator_replay)
  add_test(NAME evaluate_short_trot
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/evaluate_short_trot.py ${CMAKE_SOURCE_DIR}
            ${CMAKE_BINARY_DIR} ${LEGWHEEL_LOOPBACK_XML})
  set_tests_properties(evaluate_short_trot PROPERTIES LABELS "dds;integration" TIMEOUT 600)
endif()

# The report's lift-off count (scripts/report/windows.py) on small synthetic runs.
add_test(NAME report_liftoff_count
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/liftoff_count_test.py ${CMAKE_SOURCE_DIR})
set_tests_properties(report_liftoff_count PROPERTIES LABELS integration TIMEOUT 60)

# Wheel mode offline: every rolling leg on the theta0 stop is seen in stance by the final
# detector of the shipped config.
if(TARGET sim_server AND TARGET estimator_replay)
  add_test(NAME wheel_replay_final_detector_sees_stance_at_the_stop
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/wheel_replay_stance.sh $<TARGET_FILE:sim_server>
            $<TARGET_FILE:estimator_replay>)
  set_tests_properties(wheel_replay_final_detector_sees_stance_at_the_stop PROPERTIES
    LABELS integration TIMEOUT 120)
  # Wheel mode, one leg lifted on purpose: the truth shows the lift, the final detector sees it.
  add_test(NAME wheel_lift_replay_final_detector_sees_the_lifted_wheel
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/wheel_lift_replay.sh $<TARGET_FILE:sim_server>
            $<TARGET_FILE:estimator_replay>)
  set_tests_properties(wheel_lift_replay_final_detector_sees_the_lifted_wheel PROPERTIES
    LABELS integration TIMEOUT 300)
endif()

# `cmake --install` into a temporary prefix: the installed executables run and read the
# installed config and gait files.
if(TARGET sim_server AND TARGET estimator_replay)
  add_test(NAME install_uses_installed_data
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_check.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(install_uses_installed_data PROPERTIES LABELS integration TIMEOUT 120)
endif()

# Two hosts over a real link: sim_server and estimator_service in two network namespaces joined
# by a veth pair (scripts/net/netlab.py), lockstep trot 3 s, every sample answered and equal to
# the offline replay. Then the short impairment matrix: veth and 10 % loss each way (through
# link_emulator), lockstep 3 s, every sample answered and equal to the replay; no sample's loss
# recovery (first write to the write of the copy that got answered, less the simulator's own
# delays) over 50 ms, and all loss recovery together at most the veth run's loop time (the 2x
# target without this shared 2-core machine's stalls, which reach ~100 ms at times even
# without loss and are reported apart; the loop times are in scripts/net/impair_matrix.py's
# table, transport/README.md). Before the
# best-effort loop topics and the lockstep resend the same run took 130 s with samples up to
# 946 ms. Run serially. Skipped
# (exit 77, reason printed) where namespaces cannot be made (not root, no `ip netns`); the
# namespaces are deleted on every exit path.
if(HAVE_DDS AND TARGET sim_server AND TARGET estimator_service AND TARGET estimator_replay
   AND TARGET estimate_score)
  set(NETNS_MATRIX ${CMAKE_SOURCE_DIR}/scripts/net/impair_matrix.py --build-dir ${CMAKE_BINARY_DIR}
      --modes lockstep --duration 3 --check-replay)
  add_test(NAME netns_lockstep_two_hosts_equals_replay COMMAND ${NETNS_MATRIX} --cases veth)
  add_test(NAME netns_impair_matrix_short_loss10_lockstep
    COMMAND ${NETNS_MATRIX} --cases veth,loss10 --max-recovery-ms 50 --max-recovery-share 1)
  set_tests_properties(netns_lockstep_two_hosts_equals_replay
    netns_impair_matrix_short_loss10_lockstep PROPERTIES
    LABELS "dds;integration;netns" SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)
endif()

# The robustness matrix command (scripts/robustness) on its tiny matrix: a table entry for
# every cell, --resume, and 3 shards merged equal to the unsharded run.
if(TARGET sim_server AND TARGET estimator_replay)
  add_test(NAME robustness_tiny_matrix
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/robustness_tiny.py ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
  set_tests_properties(robustness_tiny_matrix PROPERTIES LABELS integration TIMEOUT 300)
endif()

# Robotics viewers (web/): real clients written by others, run by node (web/tests, packages
# pinned by web/package-lock.json). The .msg files against the IDL; then a 20 s lockstep trot is
# recorded once (fixture) for the MCAP read-back (@mcap/core + @foxglove/rosmsg2-serialization)
# and the replay page in headless Chromium (playwright-core); the live bridge is tested with
# @foxglove/ws-protocol's client during its own lockstep run. Exit 77 = node not installed.
set(NODE_TEST ${CMAKE_CURRENT_SOURCE_DIR}/node_test.sh)
add_test(NAME web_msg_files_match_idl
  COMMAND ${NODE_TEST} msg_vs_idl.test.mjs ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(web_msg_files_match_idl PROPERTIES LABELS integration SKIP_RETURN_CODE 77
  TIMEOUT 60)
if(HAVE_DDS AND TARGET sim_server AND TARGET estimator_service)
  set(WEB_TROT_DIR ${CMAKE_CURRENT_BINARY_DIR}/web_trot)
  add_test(NAME web_record_trot_fixture
    COMMAND ${NODE_TEST} record_fixture.mjs ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} ${WEB_TROT_DIR} 20)
  set_tests_properties(web_record_trot_fixture PROPERTIES LABELS "dds;integration"
    SKIP_RETURN_CODE 77 TIMEOUT 300 FIXTURES_SETUP web_trot)
  add_test(NAME web_mcap_export_reads_back_equal
    COMMAND ${NODE_TEST} mcap_export.test.mjs ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} ${WEB_TROT_DIR})
  add_test(NAME web_replay_page_in_chromium
    COMMAND ${NODE_TEST} page.test.mjs ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR} ${WEB_TROT_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/web_page)
  set_tests_properties(web_mcap_export_reads_back_equal web_replay_page_in_chromium PROPERTIES
    LABELS integration SKIP_RETURN_CODE 77 TIMEOUT 300 FIXTURES_REQUIRED web_trot)
  if(TARGET foxglove_bridge)
    add_test(NAME foxglove_bridge_serves_ws_protocol_client
      COMMAND ${NODE_TEST} bridge.test.mjs ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}
              ${CMAKE_CURRENT_BINARY_DIR}/foxglove_bridge_run)
    set_tests_properties(foxglove_bridge_serves_ws_protocol_client PROPERTIES
      LABELS "dds;integration" SKIP_RETURN_CODE 77 TIMEOUT 180)
  endif()
endif()
