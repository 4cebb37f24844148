# Benchmarks: one folder per module, each with its own CMakeLists.txt (bench_<module> executables).
find_package(benchmark REQUIRED)
# Benchmarks measure the build type's code: not the test code's -O1 -g1 (tests/CMakeLists.txt).
get_directory_property(bench_options COMPILE_OPTIONS)
if(CLEARRIG_TEST_OPT_FLAGS)
  list(REMOVE_ITEM bench_options ${CLEARRIG_TEST_OPT_FLAGS})
endif()
set_directory_properties(PROPERTIES COMPILE_OPTIONS "${bench_options}")
file(GLOB bench_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(d ${bench_dirs})
  if(IS_DIRECTORY ${d} AND EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
