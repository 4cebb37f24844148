# Complex-plane geometry: D regions for eigenvalue clearance (used by poly/ and criteria/).
add_library(clearance_geometry d_region.cc)
clearrig_core_library(clearance_geometry)
