// Between Python objects and what the library takes: JSON results as dicts, keyword arguments as
// the configuration's YAML sections (one binder, the CLI's checks and messages).
#pragma once

#include <pybind11/pybind11.h>
#include <yaml-cpp/yaml.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "itmnav/core/types.h"

namespace itmnav::python {

namespace py = pybind11;

py::object toPython(const nlohmann::json& j);

/// A Python scalar (bool, int, float, str) as a YAML scalar; TypeError naming `name` otherwise.
YAML::Node toYaml(const py::handle& value, const std::string& name);

/// Keyword arguments spread over configuration sections: a key is a field of one of `sections`
/// (its unit suffix _m, _deg, _rad or _m2 may be left off: max_error for max_error_m), or a
/// section's name with a dict of its fields. An unknown or ambiguous key is a TypeError that
/// names it and lists what `function` takes. Keys in `skip` are left to the caller.
YAML::Node kwargsToConfig(const py::kwargs& kwargs, const std::vector<std::string>& sections, const std::string& function,
                          const std::vector<std::string>& skip = {});

/// (x, y) or (x, y, z) as a point; a missing z is NaN (the surface under x, y).
Point toPoint(const py::handle& value, const std::string& name);

}  // namespace itmnav::python
