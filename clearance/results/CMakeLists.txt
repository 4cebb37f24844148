# The results vocabulary (statuses, labels, verdicts, records): header-only, the bottom layer.
add_library(clearance_results INTERFACE)
set_property(GLOBAL APPEND PROPERTY CLEARRIG_CORE_TARGETS clearance_results)
