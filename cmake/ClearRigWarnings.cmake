# Warnings are set in exactly one place: every project target calls clearrig_set_warnings().
function(clearrig_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
  if(CLEARRIG_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# The pure core may include only Eigen, yaml-cpp, muparser and the standard library.
# Its targets get a directory of poison headers first on the include path, so an
# include of SQLite, CivetWeb or Fast DDS in the core fails to compile with a clear #error.
# Their own include path comes from clearrig_stage_core_includes() (ClearRigLayers.cmake).
function(clearrig_core_library target)
  clearrig_set_warnings(${target})
  target_include_directories(${target} BEFORE PRIVATE ${PROJECT_SOURCE_DIR}/cmake/core_poison)
  target_link_libraries(${target} PUBLIC Eigen3::Eigen)
  set_property(GLOBAL APPEND PROPERTY CLEARRIG_CORE_TARGETS ${target})
endfunction()

# Register a GoogleTest executable with CTest under a label (unit, rig, web, cli, dds, ...).
function(clearrig_add_gtest name label)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  clearrig_set_warnings(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main Threads::Threads)
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_test(NAME ${name} COMMAND ${name} --gtest_color=no)
  set(env "CLEARRIG_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "CLEARRIG_BINARY_DIR=${PROJECT_BINARY_DIR}"
          "FASTRTPS_DEFAULT_PROFILES_FILE=${CLEARRIG_DDS_PROFILE}")
  if(CLEARRIG_ASAN_OPTIONS)  # a CLEARRIG_SANITIZE build (ClearRigSanitizers.cmake)
    list(APPEND env "${CLEARRIG_ASAN_OPTIONS}")
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${label}" TIMEOUT ${ARG_TIMEOUT} ENVIRONMENT "${env}")
endfunction()
