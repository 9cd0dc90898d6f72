add_executable(model_info model_info.cpp)
target_link_libraries(model_info PRIVATE legwheel_model CLI11::CLI11)
install(TARGETS model_info RUNTIME DESTINATION bin)
