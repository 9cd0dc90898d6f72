# foxglove_bridge: serves the robot's DDS topics to Foxglove over the Foxglove WebSocket protocol
# (foxglove.websocket.v1), ROS 2 schemas (ros2msg) and the DDS wire bytes as CDR payloads.
# WebSocket from Debian's websocketpp + standalone asio, JSON from nlohmann-json.
if(NOT LEGWHEEL_WITH_DDS)
  return()
endif()
find_path(WEBSOCKETPP_INCLUDE_DIR websocketpp/server.hpp)
find_path(ASIO_INCLUDE_DIR asio.hpp)
find_package(nlohmann_json 3 QUIET)
if(NOT WEBSOCKETPP_INCLUDE_DIR OR NOT ASIO_INCLUDE_DIR OR NOT nlohmann_json_FOUND)
  message(STATUS "foxglove_bridge: not built (needs libwebsocketpp-dev, libasio-dev, nlohmann-json3-dev)")
  return()
endif()
find_package(CycloneDDS REQUIRED)
find_package(Threads REQUIRED)

# The message definitions, embedded: every .msg of the project's package and the standard ROS 2
# interfaces in web/msg, as one generated source (msg_texts.cpp: {"pkg/Type", "text"}).
file(GLOB LEGWHEEL_MSG_FILES ${PROJECT_SOURCE_DIR}/idl/legwheel_msgs/msg/*.msg)
file(GLOB_RECURSE STD_MSG_FILES ${PROJECT_SOURCE_DIR}/web/msg/*.msg)
set(MSG_ENTRIES "")
foreach(f ${LEGWHEEL_MSG_FILES} ${STD_MSG_FILES})
  get_filename_component(type ${f} NAME_WE)
  get_filename_component(dir ${f} DIRECTORY)
  get_filename_component(pkg ${dir} NAME)
  if(pkg STREQUAL "msg")  # idl/<pkg>/msg/<Type>.msg
    get_filename_component(dir ${dir} DIRECTORY)
    get_filename_component(pkg ${dir} NAME)
  endif()
  file(READ ${f} text)
  string(APPEND MSG_ENTRIES "    {\"${pkg}/${type}\", R\"msgtext(${text})msgtext\"},\n")
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${LEGWHEEL_MSG_FILES} ${STD_MSG_FILES})
configure_file(src/msg_texts.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/msg_texts.cpp @ONLY)

add_library(legwheel_foxglove_bridge STATIC
  src/dds_tap.cpp
  src/protocol.cpp
  src/schemas.cpp
  src/ws_server.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/msg_texts.cpp)
target_include_directories(legwheel_foxglove_bridge
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src
  SYSTEM PUBLIC ${WEBSOCKETPP_INCLUDE_DIR} ${ASIO_INCLUDE_DIR})
target_compile_definitions(legwheel_foxglove_bridge PUBLIC ASIO_STANDALONE _WEBSOCKETPP_CPP11_STL_)
# legwheel_idl: only for the generated topic descriptors (the type names and keys Cyclone matches
# on); the payloads stay serialized, no generated struct is ever read.
target_link_libraries(legwheel_foxglove_bridge
  PUBLIC legwheel_transport nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE legwheel_idl CycloneDDS::ddsc)

add_executable(foxglove_bridge main.cpp)
target_link_libraries(foxglove_bridge PRIVATE legwheel_foxglove_bridge CLI11::CLI11)
install(TARGETS foxglove_bridge RUNTIME DESTINATION bin)
