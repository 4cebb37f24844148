# DDS types: C++ is generated at build time by fastddsgen into ${CMAKE_BINARY_DIR}/idl_gen
# (never committed). Users include "idl_gen/clearrigPubSubTypes.h" and link clearrig_idl.
find_program(FASTDDSGEN fastddsgen REQUIRED)
set(idl_files clearrig)
set(idl_out ${CMAKE_BINARY_DIR}/idl_gen)
file(MAKE_DIRECTORY ${idl_out})
set(idl_sources)
foreach(name ${idl_files})
  set(outs ${idl_out}/${name}.cxx ${idl_out}/${name}.h
           ${idl_out}/${name}PubSubTypes.cxx ${idl_out}/${name}PubSubTypes.h)
  add_custom_command(
    OUTPUT ${outs}
    # Quiet on success; fastddsgen's log is printed when it fails or produces nothing.
    COMMAND sh -c "\"$0\" -replace -d \"$1\" \"$2\" > \"$1/$3.log\" 2>&1 && test -s \"$1/$3PubSubTypes.cxx\" || { cat \"$1/$3.log\"; exit 1; }"
            ${FASTDDSGEN} ${idl_out} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl ${name}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  list(APPEND idl_sources ${outs})
endforeach()
add_library(clearrig_idl STATIC ${idl_sources})
set_target_properties(clearrig_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Generated code: no project warnings; SYSTEM so its headers do not warn in our targets.
target_include_directories(clearrig_idl SYSTEM PUBLIC ${CMAKE_BINARY_DIR} ${idl_out})
target_link_libraries(clearrig_idl PUBLIC fastrtps fastcdr)
