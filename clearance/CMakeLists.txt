# The pure core. Each concept folder is its own target; all link only Eigen, yaml-cpp, muparser.
# Targets: clearance_util, clearance_results (the results vocabulary), clearance_geometry,
#          clearance_lti, clearance_models, clearance_mu, clearance_poly, clearance_prob,
#          clearance_criteria, clearance_campaign, clearance_runner. The executable is in cli/.
# The allowed include edges between them are declared in cmake/layers.txt (test `layering`).
foreach(sub util results geometry lti models mu poly prob criteria campaign runner)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
# Every core target is defined: give each the include path of what it links.
clearrig_stage_core_includes()
