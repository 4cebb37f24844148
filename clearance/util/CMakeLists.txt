add_library(clearance_util log.cc random.cc yaml_view.cc)
clearrig_core_library(clearance_util)
target_link_libraries(clearance_util PUBLIC yaml-cpp)
