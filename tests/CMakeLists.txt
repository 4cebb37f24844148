# Test tiers: unit/<module> (core only), cli, dds, rig (real processes), web (real server), bench.
find_package(GTest REQUIRED)
# Tests and benchmarks may include anything of the tree (the layers bind the product's targets).
include_directories(${PROJECT_SOURCE_DIR})
# Test code is compiled for build speed (docs/ci.md, "Build time"): -O1 with line tables instead
# of the build type's -O3 -g. Test objects were half of the build's CPU time; the code under
# test (the libraries and executables) keeps the build type's flags, and the benchmarks
# (tests/bench) take theirs back.
option(CLEARRIG_FAST_TEST_BUILD "Compile test code with -O1 -g1 (the code under test keeps its flags)" ON)
set(CLEARRIG_TEST_OPT_FLAGS "")
if(CLEARRIG_FAST_TEST_BUILD AND CMAKE_BUILD_TYPE STREQUAL "RelWithDebInfo")
  set(CLEARRIG_TEST_OPT_FLAGS -O1 -g1)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12's flow analysis at -O1 gives false positives the -O3 build does not: uninitialized
    # members inside Eigen's fixed-size storage, and `free` in the allocation-counting tests'
    # replaced operator delete (their operator new allocates with malloc) seen as a mismatch.
    list(APPEND CLEARRIG_TEST_OPT_FLAGS -Wno-maybe-uninitialized -Wno-mismatched-new-delete)
  endif()
  add_compile_options(${CLEARRIG_TEST_OPT_FLAGS})
endif()
file(GLOB unit_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/unit/*)
foreach(d ${unit_dirs})
  if(EXISTS ${d}/CMakeLists.txt)
    add_subdirectory(${d})
  endif()
endforeach()
if(NOT CLEARRIG_FUZZ)  # the harnesses as corpus replays (a fuzz build adds them itself, top level)
  add_subdirectory(fuzz)
endif()
foreach(sub layering cli dds rig web db lab cluster security stations interop)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
if(CLEARRIG_BUILD_BENCH AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
