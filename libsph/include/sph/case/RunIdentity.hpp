// RunIdentity: what a checkpoint must agree with for a restart to continue the same run.
//
// The configuration is the case's resolved configuration (sph/case/Case.hpp, defaults filled in) in canonical
// form: one `dotted.key.path: value` line per scalar, in file order, without comments, so that formatting and
// comments do not matter and a difference can be named by its key. Left out are the keys that change neither
// the state nor the steps a run takes, only where it stops or what it saves: controlDict.endTime,
// controlDict.threads, controlDict.progress and controlDict.checkpoint. The plugin set is one
// "MODEL=library file name" entry per model the run uses (sorted).
#pragma once
#include "sph/case/Case.hpp"
#include "sph/plugin/Registry.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace sph {

struct RunIdentity {
  std::string configuration;        // canonical text
  std::vector<std::string> plugins; // sorted
  std::uint32_t configurationHash() const;
};

// `models`: the model names the run uses (looked up in `registry` for their library).
RunIdentity runIdentity(const Case& c, const Registry& registry, const std::vector<std::string>& models);

// Canonical form of a resolved-configuration YAML text (see above).
std::string canonicalConfiguration(const std::string& resolvedYaml);

// Empty when a run with identity `now` may continue from a checkpoint written with `then`; else a one-line
// reason naming the first differing key or plugin ("controlDict.cfl was 0.2, is now 0.3").
std::string identityMismatch(const RunIdentity& then, const RunIdentity& now);

} // namespace sph
