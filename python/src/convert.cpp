#include "convert.h"

#include <pybind11/numpy.h>

#include <algorithm>
#include <cmath>

#include "config.h"

namespace itmnav::python {

py::object toPython(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      py::list l;
      for (const auto& v : j) l.append(toPython(v));
      return std::move(l);
    }
    case nlohmann::json::value_t::object: {
      py::dict d;
      for (const auto& [k, v] : j.items()) d[py::str(k)] = toPython(v);
      return std::move(d);
    }
    default: return py::none();
  }
}

YAML::Node toYaml(const py::handle& value, const std::string& name) {
  if (py::isinstance<py::bool_>(value)) return YAML::Node(value.cast<bool>());
  if (py::isinstance<py::int_>(value)) return YAML::Node(value.cast<long long>());
  if (py::isinstance<py::float_>(value)) return YAML::Node(value.cast<double>());
  if (py::isinstance<py::str>(value)) return YAML::Node(value.cast<std::string>());
  throw py::type_error(name + ": expected a number, a bool or a string, got " + std::string(py::str(value.get_type().attr("__name__"))));
}

namespace {

/// The section and field `key` names, or empty when none.
std::vector<std::pair<std::string, std::string>> matches(const std::string& key, const std::vector<std::string>& sections) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& s : sections) {
    for (const auto& field : cli::configSectionKeys(s)) {
      bool hit = field == key;
      for (const char* suffix : {"_m", "_deg", "_rad", "_m2"}) hit = hit || field == key + suffix;
      if (hit) out.emplace_back(s, field);
    }
  }
  return out;
}

std::string takes(const std::vector<std::string>& sections, const std::vector<std::string>& skip) {
  std::string list;
  for (const auto& k : skip) list += (list.empty() ? "" : ", ") + k;
  for (const auto& s : sections) {
    list += (list.empty() ? "" : "; ") + s + ": ";
    const auto keys = cli::configSectionKeys(s);
    for (std::size_t i = 0; i < keys.size(); ++i) list += (i ? ", " : "") + keys[i];
  }
  return list;
}

}  // namespace

YAML::Node kwargsToConfig(const py::kwargs& kwargs, const std::vector<std::string>& sections, const std::string& function,
                          const std::vector<std::string>& skip) {
  YAML::Node root(YAML::NodeType::Map);
  for (const auto& [k, v] : kwargs) {
    const std::string key = py::str(k);
    if (std::find(skip.begin(), skip.end(), key) != skip.end()) continue;
    if (std::find(sections.begin(), sections.end(), key) != sections.end()) {
      if (!py::isinstance<py::dict>(v)) throw py::type_error(function + "(): " + key + "= expects a dict of its fields");
      for (const auto& [fk, fv] : v.cast<py::dict>()) {
        const std::string field = py::str(fk);
        root[key][field] = toYaml(fv, function + "(): " + key + "." + field);
      }
      continue;
    }
    const auto m = matches(key, sections);
    if (m.empty())
      throw py::type_error(function + "() got an unexpected keyword argument '" + key + "' (it takes " + takes(sections, skip) + ")");
    if (m.size() > 1)
      throw py::type_error(function + "(): keyword '" + key + "' is a field of both " + m[0].first + " and " + m[1].first +
                           "; pass it as " + m[0].first + "={...} or " + m[1].first + "={...}");
    root[m[0].first][m[0].second] = toYaml(v, function + "(): " + key);
  }
  return root;
}

Point toPoint(const py::handle& value, const std::string& name) {
  std::vector<double> v;
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a || a.ndim() != 1) {
    PyErr_Clear();
    throw py::type_error(name + ": expected (x, y) or (x, y, z) numbers");
  }
  v.assign(a.data(), a.data() + a.size());
  if (v.size() != 2 && v.size() != 3) throw py::value_error(name + ": expected 2 or 3 numbers, got " + std::to_string(v.size()));
  for (double x : v)
    if (!std::isfinite(x)) throw py::value_error(name + ": expected finite numbers");
  return Point(v[0], v[1], v.size() == 3 ? v[2] : NAN);
}

}  // namespace itmnav::python
