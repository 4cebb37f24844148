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

# A harness tests/fuzz/<name>.cc as the executable <name>. With CLEARRIG_FUZZ: a libFuzzer
# binary (deploy/run-fuzz.sh). Without (the normal build): a replay binary (replay_main.cc)
# whose own code is compiled with ASan+UBSan (the libraries it links are not: the whole-build
# sanitizers are deploy/run-fuzz.sh --ci and CLEARRIG_SANITIZE), and the ctest entry
# fuzz_replay_<name> replaying the committed corpus tests/fuzz/corpus/<name>/.
function(clearrig_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(CLEARRIG_FUZZ)
    add_executable(${name} ${name}.cc ${ARG_SOURCES})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${name} ${name}.cc replay_main.cc ${ARG_SOURCES})
    if(NOT CLEARRIG_SANITIZE AND NOT CLEARRIG_TSAN)
      target_compile_options(${name} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
      # Eigen stops trusting glibc's 16-byte malloc alignment under __SANITIZE_ADDRESS__ and
      # keeps the pointer in front of each block instead: a vector allocated by the (plain)
      # libraries and freed here would be freed the other way. One convention for both.
      target_compile_definitions(${name} PRIVATE EIGEN_MALLOC_ALREADY_ALIGNED=1)
      target_link_options(${name} PRIVATE -fsanitize=address,undefined)
    endif()
    add_test(NAME fuzz_replay_${name} COMMAND ${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_replay_${name} PROPERTIES LABELS unit TIMEOUT 300
      ENVIRONMENT "ASAN_OPTIONS=halt_on_error=1:abort_on_error=1:detect_leaks=1;UBSAN_OPTIONS=halt_on_error=1:abort_on_error=1:print_stacktrace=1")
  endif()
  clearrig_set_warnings(${name})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
endfunction()
