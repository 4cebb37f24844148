#error "clearance core must not include <fastrtps/fastrtps_all.h>: the core links only Eigen, yaml-cpp and muparser; put adapters in db/, web/ or rig/"
