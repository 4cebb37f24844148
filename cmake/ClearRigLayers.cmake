# The core targets' include paths expose only what they link (docs/architecture.md).
# clearance_<m> is the module clearance/<m>. Each core target gets, instead of the source root,
# a directory of its own in the build tree, core_include/<target>/clearance/, holding a link to
# its module and to the module of every core target it links (transitively). An include of any
# other module of the core then fails to compile ("No such file or directory"); the ctest
# `layering` checks the order of cmake/layers.txt on top of that.

# The core targets `target` links, itself included, transitively.
function(_clearrig_core_closure target out)
  set(seen "")
  set(todo ${target})
  while(todo)
    list(POP_FRONT todo t)
    if(t IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${t})
    # What the target links: LINK_LIBRARIES (an interface library has only its interface).
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(libs ${t} INTERFACE_LINK_LIBRARIES)
    else()
      get_target_property(libs ${t} LINK_LIBRARIES)
    endif()
    if(NOT libs)
      set(libs "")
    endif()
    foreach(lib ${libs})
      if(lib MATCHES "^clearance_[a-z]+$" AND TARGET ${lib})
        list(APPEND todo ${lib})
      endif()
    endforeach()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

# Call once every core target is defined (end of clearance/CMakeLists.txt).
function(clearrig_stage_core_includes)
  get_property(core GLOBAL PROPERTY CLEARRIG_CORE_TARGETS)
  foreach(t ${core})
    _clearrig_core_closure(${t} closure)
    set(dir ${PROJECT_BINARY_DIR}/core_include/${t})
    file(REMOVE_RECURSE ${dir})
    file(MAKE_DIRECTORY ${dir}/clearance)
    foreach(dep ${closure})
      string(REGEX REPLACE "^clearance_" "" module ${dep})
      if(NOT IS_DIRECTORY ${PROJECT_SOURCE_DIR}/clearance/${module})
        message(FATAL_ERROR "core target ${dep}: no folder clearance/${module}")
      endif()
      file(CREATE_LINK ${PROJECT_SOURCE_DIR}/clearance/${module} ${dir}/clearance/${module} SYMBOLIC)
    endforeach()
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "INTERFACE_LIBRARY")
      target_include_directories(${t} INTERFACE ${dir})
    else()
      target_include_directories(${t} PUBLIC ${dir})
    endif()
  endforeach()
endfunction()
