# The pure core. Each concept folder is its own target; all link only Eigen, yaml-cpp, muparser.
# Targets: clearance_lti, clearance_models, clearance_mu, clearance_poly, clearance_prob,
#          clearance_criteria, clearance_campaign, clearance_runner. The executable is in cli/.
foreach(sub util lti models mu poly prob criteria campaign runner)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
