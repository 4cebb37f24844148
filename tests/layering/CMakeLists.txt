# The layering check (cmake/layers.txt, docs/architecture.md): ctest `layering` checks the
# tree; layering_test checks the checker on a fixture with wrong includes.
add_library(clearrig_layering STATIC layering.cc)
clearrig_set_warnings(clearrig_layering)
target_include_directories(clearrig_layering PUBLIC ${PROJECT_SOURCE_DIR})
add_executable(layering_check layering_main.cc)
clearrig_set_warnings(layering_check)
target_link_libraries(layering_check PRIVATE clearrig_layering)
add_test(NAME layering COMMAND layering_check ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/cmake/layers.txt clearance db web rig)
set_tests_properties(layering PROPERTIES LABELS unit TIMEOUT 60)
clearrig_add_gtest(layering_test unit SOURCES layering_test.cc LIBS clearrig_layering TIMEOUT 60)
target_compile_definitions(layering_test PRIVATE CLEARRIG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
