add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE legwheel_sim CLI11::CLI11)
