# legwheel_transport: the only code that sees the generated IDL types (legwheel_idl, linked
# PRIVATE). Public headers in include/legwheel/transport speak the plain types of types.hpp.
if(NOT LEGWHEEL_WITH_DDS)
  return()
endif()
find_package(CycloneDDS REQUIRED)
find_package(Threads REQUIRED)

add_library(legwheel_transport
  src/convert.cpp
  src/dds_util.cpp
  src/endpoints.cpp
  src/estimator_link.cpp
  src/gap_bridge.cpp
  src/heap_settings.cpp
  src/latency_stats.cpp
  src/memory_lock.cpp
  src/participant.cpp
  src/realtime_priority.cpp
  src/sample_validation.cpp
  src/sim_bridge.cpp
  src/sim_loop.cpp
  src/transport_options.cpp)
target_include_directories(legwheel_transport
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(legwheel_transport
  PUBLIC legwheel_common
  PRIVATE legwheel_idl CycloneDDS::ddsc Threads::Threads)
set_target_properties(legwheel_transport PROPERTIES POSITION_INDEPENDENT_CODE ON)

# For the transport's own tests only (tests/unit/transport): the internal headers and the
# generated types, to test the conversions directly. Nothing else may link this.
add_library(legwheel_transport_internal INTERFACE)
target_include_directories(legwheel_transport_internal INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(legwheel_transport_internal INTERFACE legwheel_transport legwheel_idl
  CycloneDDS::ddsc)
