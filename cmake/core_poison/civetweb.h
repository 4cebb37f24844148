#error "clearance core must not include <civetweb.h>: the core links only Eigen, yaml-cpp and muparser; put adapters in db/, web/ or rig/"
