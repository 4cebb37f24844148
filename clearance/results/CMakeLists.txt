# The results vocabulary (statuses, labels, verdicts, records): header-only, the bottom layer.
add_library(clearance_results INTERFACE)
target_include_directories(clearance_results INTERFACE ${PROJECT_SOURCE_DIR})
