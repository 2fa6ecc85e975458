// caseLibraryLoader: the LibraryLoader (sph/case/Case.hpp) that loads a case's controlDict.libs with a
// PluginLoader, each refusal a UserError at its `libs` entry; a plugin that is not found gets the available plugin
// IDs as its hint. `sphRun` and the tests that run cases with plugin boundary conditions load libraries with it.
#pragma once
#include "sph/case/Case.hpp"
#include "sph/plugin/PluginLoader.hpp"

namespace sph {

// The loader must outlive every loadCase call the result is given to.
LibraryLoader caseLibraryLoader(PluginLoader& loader);

} // namespace sph
