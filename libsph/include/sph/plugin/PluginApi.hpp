// The plugin ABI. A plugin is a MODULE library that exports one extern "C" function,
//   const sph::PluginDescriptor* sph_plugin_descriptor();
// returning its ABI version, the libsph version it was built against and its register function.
//
// In a model file, write
//   SPH_PLUGIN(MyModel)
//   void sph_register_MyModel(sph::Registry& r) { r.add(sph::makeEntry<MyModel>({...})); }
// When the file is compiled into a MODULE (SPH_PLUGIN_MODULE defined by sph_add_plugin), SPH_PLUGIN also
// emits the descriptor; when linked statically (tests), only sph_register_MyModel exists and is called
// explicitly from a generated list, so nothing relies on static initialisers.
#pragma once
#include "sph/core/Version.hpp"
#include "sph/plugin/Registry.hpp"

namespace sph {

inline constexpr int kPluginAbiVersion = 3; // 2: Operator::rowModelNames(); 3: Operator::buildWith()

struct PluginDescriptor {
  int abiVersion;
  const char* libsphVersion;
  const char* pluginName;
  void (*registerAll)(Registry&);
};

} // namespace sph

#ifdef SPH_PLUGIN_MODULE
#define SPH_PLUGIN_DESCRIPTOR(ID)                                                                              \
  extern "C" __attribute__((visibility("default"))) const ::sph::PluginDescriptor* sph_plugin_descriptor() {  \
    static const ::sph::PluginDescriptor d{::sph::kPluginAbiVersion, SPH_VERSION_STRING, #ID,                  \
                                           &sph_register_##ID};                                              \
    return &d;                                                                                                \
  }
#else
#define SPH_PLUGIN_DESCRIPTOR(ID)
#endif

#define SPH_PLUGIN(ID)                                                                                        \
  void sph_register_##ID(::sph::Registry&);                                                                   \
  SPH_PLUGIN_DESCRIPTOR(ID)
