# sph_add_plugin(<ID> <sources...>)
#
# Builds the operator plugin sphplugin_<ID>.so (a MODULE library exporting sph_plugin_descriptor) into the
# directory the apps search (<prefix>/lib/sph/plugins). In the libsph source tree it also builds an OBJECT
# library of the same sources and records <ID>, so the tests can link every plugin statically and call
# sph_register_<ID>() from a generated list: a new model needs this one CMake line and nothing else.
#
# sph_add_plugin(<ID> <sources...> NO_STATIC) builds the .so only: for a boundary-condition plugin, whose model
# registers itself into the process-wide boundary-condition table when the library is loaded (a static copy in
# the test binaries would register the same name a second time when a test loads the .so).
function(sph_add_plugin id)
  cmake_parse_arguments(P "NO_STATIC" "" "" ${ARGN})
  set(srcs ${P_UNPARSED_ARGUMENTS})
  if(TARGET sph::libsph)
    set(lib sph::libsph)
  else()
    set(lib libsph)
  endif()
  add_library(sphplugin_${id} MODULE ${srcs})
  target_link_libraries(sphplugin_${id} PRIVATE ${lib})
  target_compile_definitions(sphplugin_${id} PRIVATE SPH_PLUGIN_MODULE)
  set_target_properties(sphplugin_${id} PROPERTIES PREFIX "" OUTPUT_NAME sphplugin_${id}
    CXX_VISIBILITY_PRESET hidden)
  if(DEFINED SPH_PLUGIN_OUTPUT_DIR)
    set_target_properties(sphplugin_${id} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SPH_PLUGIN_OUTPUT_DIR})
  endif()
  if(SPH_IN_TREE AND NOT P_NO_STATIC)
    add_library(sphstatic_${id} OBJECT ${srcs})
    target_link_libraries(sphstatic_${id} PUBLIC libsph)
    set_property(GLOBAL APPEND PROPERTY SPH_STATIC_PLUGINS ${id})
  endif()
  if(SPH_IN_TREE)
    set_property(GLOBAL APPEND PROPERTY SPH_PLUGINS ${id}) # every in-tree plugin (the tests depend on their .so)
    install(TARGETS sphplugin_${id} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/sph/plugins)
  endif()
endfunction()
