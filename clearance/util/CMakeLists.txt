add_library(clearance_util log.cc)
clearrig_core_library(clearance_util)
