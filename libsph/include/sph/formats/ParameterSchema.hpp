// The YAML side of declared parameters (sph/core/Parameters.hpp): a section's groups as the schema of its file,
// and a validated file read into ParameterValues.
#pragma once
#include "sph/core/Parameters.hpp"
#include "sph/formats/YamlSchema.hpp"

namespace sph::yaml {

// Every group of the section, in order: a top-level group's keys directly, a keyed group as an optional mapping
// (empty by default, so its defaults are filled in).
Schema parameterSchema(const std::string& section);

// The values of a document validated against parameterSchema(section) (defaults filled in). A value that failed
// validation was reported there and keeps its default here. Each value read keeps its location in `file`.
ParameterValues readParameters(const YAML::Node& document, const std::string& section, const std::string& file = {});

} // namespace sph::yaml
