# HTTP tests: a real server on an ephemeral loopback port over a real SQLite file.
clearrig_add_gtest(test_web_api web
  SOURCES web_api_test.cc web_bad_input_test.cc web_concurrency_test.cc web_map_text_test.cc
    web_compare_test.cc json_text_test.cc web_report_test.cc
  LIBS clearrig_web clearrig_compare clearrig_db nlohmann_json::nlohmann_json
  TIMEOUT 120)
target_include_directories(test_web_api PRIVATE ${PROJECT_SOURCE_DIR})

# The dashboard in headless Chromium (skipped when /usr/bin/chromium is missing).
clearrig_add_gtest(test_web_page web
  SOURCES web_page_test.cc
  LIBS clearrig_web clearrig_db nlohmann_json::nlohmann_json
  TIMEOUT 240)
target_include_directories(test_web_page PRIVATE ${PROJECT_SOURCE_DIR})

# Not a test: serves the demo data by hand (see docs/api.md).
add_executable(web_fixture_server fixture_server_main.cc)
clearrig_set_warnings(web_fixture_server)
target_include_directories(web_fixture_server PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(web_fixture_server PRIVATE clearrig_web clearrig_db)
