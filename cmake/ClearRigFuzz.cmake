# CLEARRIG_FUZZ: the libFuzzer harnesses of tests/fuzz/ (docs/ci.md, "Fuzzing"). Clang only.
# Every project target of this build gets coverage instrumentation and ASan+UBSan
# (-fsanitize=fuzzer-no-link,address,undefined); the harnesses link with -fsanitize=fuzzer
# (libFuzzer's main). Off by default: the normal GCC build is unchanged.
if(CLEARRIG_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CLEARRIG_FUZZ needs clang++ (-DCMAKE_CXX_COMPILER=clang++ "
                        "-DCMAKE_C_COMPILER=clang), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(CLEARRIG_SANITIZE OR CLEARRIG_TSAN)
    message(FATAL_ERROR "CLEARRIG_FUZZ brings its own sanitizers; turn CLEARRIG_SANITIZE/TSAN off")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# A libFuzzer harness tests/fuzz/<name>.cc as the executable <name>.
function(clearrig_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${name}.cc ${ARG_SOURCES})
  clearrig_set_warnings(${name})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()
