# Benchmarks: each subfolder (estimator/, sim/) adds its own executables.
find_package(benchmark QUIET)
foreach(sub estimator sim)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
