# Cyclone DDS (C) SCAS node for the ClearRig interop test: a third-party flight computer in
# place of rig-scas, written from docs/icd.md and idl/clearrig.idl only.
#
# Standalone:   cmake -S tests/interop/cyclone_scas -B /tmp/cyc-build && cmake --build /tmp/cyc-build
# From the project: add_subdirectory(tests/interop/cyclone_scas)
# Without Cyclone DDS (find_package fails) this directory adds nothing.
cmake_minimum_required(VERSION 3.16)

if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  project(cyclone_scas LANGUAGES C)
  set(CYCLONE_SCAS_IDL "${CMAKE_CURRENT_SOURCE_DIR}/../../../idl/clearrig.idl")
else()
  enable_language(C)
  set(CYCLONE_SCAS_IDL "${PROJECT_SOURCE_DIR}/idl/clearrig.idl")
endif()
get_filename_component(CYCLONE_SCAS_IDL "${CYCLONE_SCAS_IDL}" ABSOLUTE)

find_package(CycloneDDS QUIET)
if(NOT CycloneDDS_FOUND)
  message(STATUS "cyclone-scas: CycloneDDS not found, the Cyclone SCAS interop node is not built")
  return()
endif()
if(NOT EXISTS "${CYCLONE_SCAS_IDL}")
  message(STATUS "cyclone-scas: ${CYCLONE_SCAS_IDL} not found, the Cyclone SCAS is not built")
  return()
endif()
if(NOT COMMAND idlc_generate)
  message(STATUS "cyclone-scas: CycloneDDS has no idlc_generate(), the Cyclone SCAS is not built")
  return()
endif()

# C types and topic descriptors from the project's IDL. The structs are final (idlc's default,
# also the Fast DDS side's), so Cyclone serialises them as XCDR1 (the node also sets the data
# representation QoS to XCDR1 explicitly, README.md).
idlc_generate(TARGET cyclone_scas_idl FILES "${CYCLONE_SCAS_IDL}" DEFAULT_EXTENSIBILITY final)

add_executable(cyclone-scas cyclone_scas.c scas_law.c)
set_target_properties(cyclone-scas PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_definitions(cyclone-scas PRIVATE _POSIX_C_SOURCE=200809L
  CYCLONE_SCAS_DEFAULT_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/cyclonedds-loopback.xml")
# -ffp-contract=off: no fused multiply-add, so the law's arithmetic is the ICD's, operation by
# operation (bit-identical to the reference SCAS in lockstep).
target_compile_options(cyclone-scas PRIVATE -Wall -Wextra -Werror -ffp-contract=off)
find_package(Threads REQUIRED)
target_link_libraries(cyclone-scas PRIVATE cyclone_scas_idl CycloneDDS::ddsc Threads::Threads m)

# scas_probe: a Cyclone driver+plant stand-in for the cases the campaigns do not reach (README.md).
add_executable(cyclone-scas-probe scas_probe.c)
set_target_properties(cyclone-scas-probe PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_definitions(cyclone-scas-probe PRIVATE _POSIX_C_SOURCE=200809L)
target_compile_options(cyclone-scas-probe PRIVATE -Wall -Wextra -Werror)
target_link_libraries(cyclone-scas-probe PRIVATE cyclone_scas_idl CycloneDDS::ddsc)
