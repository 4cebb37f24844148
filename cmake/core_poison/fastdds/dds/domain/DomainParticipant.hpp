#error "clearance core must not include <fastdds/dds/domain/DomainParticipant.hpp>: the core links only Eigen, yaml-cpp and muparser; put adapters in db/, web/ or rig/"
