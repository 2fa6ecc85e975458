// Loading a case's plugin libraries (see sph/app/CaseLibraries.hpp).
#include "sph/app/CaseLibraries.hpp"
#include "sph/core/Names.hpp"

namespace sph {

LibraryLoader caseLibraryLoader(PluginLoader& loader) {
  return [&loader](const std::vector<Located<std::string>>& libs, std::vector<UserError>& errors) {
    for (const auto& lib : libs) {
      try {
        loader.load(lib.value);
      } catch (const UserError& e) {
        std::string hint = e.hint();
        if (e.message().find("not found") != std::string::npos) {
          const auto ids = PluginLoader::availableIds();
          hint += (hint.empty() ? "" : "; ") + std::string("available plugin ids: ") + (ids.empty() ? "(none)" : joinNames(ids));
        }
        errors.emplace_back(lib.where, e.message(), hint);
      }
    }
  };
}

} // namespace sph
