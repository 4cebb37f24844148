# The results vocabulary, the bottom layer above util: statuses, labels, verdicts, records
# (header-only) and the one parameter space (ParameterSpace, Distribution, UncertainParameter).
add_library(clearance_results parameter_space.cc)
clearrig_core_library(clearance_results)
target_link_libraries(clearance_results PUBLIC clearance_util)
