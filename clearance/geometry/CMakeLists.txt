# Geometry: D regions of the complex plane for eigenvalue clearance (used by poly/ and
# criteria/), and 2-D slices of parameter-space maps (poly/ and the HTTP map endpoint).
add_library(clearance_geometry d_region.cc map_slice.cc)
clearrig_core_library(clearance_geometry)
