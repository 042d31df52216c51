# One place for the warning flags of every edgetrack target.
function(edgetrack_set_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
                                             -Wconversion -Wno-sign-conversion
                                             -Wnon-virtual-dtor -Wold-style-cast)
  endif()
endfunction()

# Declares an exported library target edgetrack_<name> with alias edgetrack::<name>.
function(edgetrack_add_library name)
  add_library(edgetrack_${name} ${ARGN})
  add_library(edgetrack::${name} ALIAS edgetrack_${name})
  set_target_properties(edgetrack_${name} PROPERTIES EXPORT_NAME ${name})
  get_target_property(type edgetrack_${name} TYPE)
  if(NOT type STREQUAL "INTERFACE_LIBRARY")
    edgetrack_set_warnings(edgetrack_${name})
  endif()
  set_property(GLOBAL APPEND PROPERTY EDGETRACK_EXPORTED_TARGETS edgetrack_${name})
endfunction()
