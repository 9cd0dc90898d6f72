# Physics and unit tests of the Bullet simulation (legwheel_sim).
add_executable(sim_tests sim_physics_test.cpp sim_config_test.cpp sim_summary_test.cpp
                         sim_sensor_conditions_test.cpp sim_terrain_test.cpp
                         sim_conditions_test.cpp obstacle_layout_test.cpp)
target_link_libraries(sim_tests PRIVATE legwheel_sim GTest::gtest_main)
gtest_discover_tests(sim_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 240)

# Allocation check of the 1 kHz step: its own executable, since it interposes malloc.
add_executable(sim_alloc_tests sim_alloc_test.cpp)
target_link_libraries(sim_alloc_tests PRIVATE legwheel_sim GTest::gtest_main)
gtest_discover_tests(sim_alloc_tests DISCOVERY_TIMEOUT 60)
