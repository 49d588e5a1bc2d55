# mavex_add_plugin(NAME SOURCES src...  [LINK targets...])
#
# Builds one plugin library: a MODULE loaded at run time by mavex's Registry, with hidden symbols
# (only the three aliases of MAVEX_PLUGIN_LIBRARY are exported: API version, build id, register), linked to the shared mavex::core
# (never static: the interfaces' vtables and typeinfo must come from the one libmavex_core), and
# installed into lib/mavex/plugins, where the loader looks without any variable.
# In the mavex tree it also lands in the build tree's lib/mavex/plugins.
function(mavex_add_plugin name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LINK" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "mavex_add_plugin(${name}): SOURCES is empty")
  endif()
  add_library(${name} MODULE ${ARG_SOURCES})
  if(TARGET mavex::core)
    target_link_libraries(${name} PRIVATE mavex::core ${ARG_LINK})
  else()
    target_link_libraries(${name} PRIVATE mavex_core ${ARG_LINK})
  endif()
  set_target_properties(${name} PROPERTIES
    PREFIX "lib"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    INSTALL_RPATH "$ORIGIN/../..")
  if(DEFINED MAVEX_BUILD_PLUGIN_DIR)  # in the mavex tree
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MAVEX_BUILD_PLUGIN_DIR})
  endif()
  if(DEFINED MAVEX_PLUGIN_INSTALL_DIR)  # out of tree, from find_package(mavex)
    install(TARGETS ${name} LIBRARY DESTINATION ${MAVEX_PLUGIN_INSTALL_DIR})
  else()
    install(TARGETS ${name} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/${MAVEX_PLUGIN_SUBDIR})
  endif()
endfunction()
