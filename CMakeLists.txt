cmake_minimum_required(VERSION 3.22)
project(ClearRig VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(CLEARRIG_WERROR "Treat warnings as errors (CI)" OFF)
option(CLEARRIG_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(CLEARRIG_TSAN "Build with ThreadSanitizer" OFF)
option(CLEARRIG_BUILD_TESTS "Build the tests" ON)
option(CLEARRIG_BUILD_BENCH "Build the benchmarks" ON)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(ClearRigWarnings)
include(ClearRigSanitizers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(muparser REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(civetweb CONFIG REQUIRED)
find_package(Threads REQUIRED)

# Release RelWithDebInfo keeps -O2; the numerical core wants -O3 for Eigen fixed-size code.
string(REPLACE "-O2" "-O3" CMAKE_CXX_FLAGS_RELWITHDEBINFO "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")

set(CLEARRIG_VERSION ${PROJECT_VERSION})
set(CLEARRIG_DDS_PROFILE ${PROJECT_SOURCE_DIR}/deploy/dds/profiles.xml)

enable_testing()

add_subdirectory(idl)
add_subdirectory(clearance)
add_subdirectory(db)
add_subdirectory(web)
add_subdirectory(rig)
add_subdirectory(clearance/cli)
if(CLEARRIG_BUILD_TESTS)
  add_subdirectory(tests)
endif()
