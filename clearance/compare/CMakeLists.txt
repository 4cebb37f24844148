# compare: the clearance regression gate and the JUnit report as a library over the typed read
# side of db/ (docs/architecture.md). `clearance compare`, `clearance run --junit` and
# GET /api/v1/compare render what it returns.
add_library(clearrig_compare
  stored_run.cc
  campaign_relation.cc
  findings.cc
  compare_points.cc
  compare_boxes.cc
  compare_estimates.cc
  compare.cc
  format.cc
  junit.cc
)
clearrig_set_warnings(clearrig_compare)
target_include_directories(clearrig_compare PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(clearrig_compare PUBLIC clearrig_db clearance_results yaml-cpp
  nlohmann_json::nlohmann_json)
