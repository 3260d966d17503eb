// jointdyn/python/module_common.hpp: what the Python module's files share (pybind11 is included only
// by src/python/): the JSON -> Python conversion, the keyword options with the CLI's refusals, and
// the functions defined outside jointdyn_module.cpp.
#pragma once
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "io/writers/output.hpp"
#include "io/text/text.hpp"

namespace py = pybind11;

namespace jointdyn::python {
using io::Json;

inline py::object to_python(const Json& j) {
  switch (j.type()) {
    case Json::value_t::null: return py::none();
    case Json::value_t::boolean: return py::bool_(j.get<bool>());
    case Json::value_t::number_integer: return py::int_(j.get<long long>());
    case Json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case Json::value_t::number_float: return py::float_(j.get<double>());
    case Json::value_t::string: return py::str(j.get<std::string>());
    case Json::value_t::array: {
      py::list l;
      for (const auto& e : j) l.append(to_python(e));
      return std::move(l);
    }
    case Json::value_t::object: {
      py::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[py::str(it.key())] = to_python(it.value());
      return std::move(d);
    }
    default: return py::none();
  }
}

inline std::string num_text(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

//! The keyword options of one function: unknown names are a TypeError with a did-you-mean.
class Options {
 public:
  Options(std::string fn, const py::kwargs& kw, const std::vector<std::string>& allowed) : fn_(std::move(fn)) {
    for (auto item : kw) {
      const std::string name = py::cast<std::string>(item.first);
      bool known = false;
      for (const auto& a : allowed) known = known || a == name;
      if (!known) {
        const std::string hint = io::closest_match(name, allowed);
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        throw py::type_error(fn_ + "() got an unexpected keyword argument '" + name + "'" +
                             (hint.empty() ? "" : " (did you mean '" + hint + "'?)") + "; options: " + list);
      }
      if (!item.second.is_none()) values_[name] = py::reinterpret_borrow<py::object>(item.second);
    }
  }
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  py::object raw(const std::string& name) const { return values_.at(name); }
  //! Sets *out when the option was given (and not None); TypeError when it has the wrong type.
  template <class T>
  bool get(const std::string& name, T* out) const {
    auto it = values_.find(name);
    if (it == values_.end()) return false;
    try {
      *out = it->second.cast<T>();
    } catch (const py::cast_error&) {
      throw py::type_error(fn_ + "(): option '" + name + "' has the wrong type (" +
                           py::cast<std::string>(py::str(it->second.get_type().attr("__name__"))) + ")");
    }
    return true;
  }

 private:
  std::string fn_;
  std::map<std::string, py::object> values_;
};

//! "joint2=1:1" or a list of those, as a repeatable flag.
inline std::vector<std::string> texts(const py::object& v) {
  if (py::isinstance<py::str>(v)) return {py::cast<std::string>(v)};
  return py::cast<std::vector<std::string>>(v);
}

//! set={"Jm": 2e-4} or ["Jm=2e-4"], as --set KEY=VALUE.
inline std::vector<std::string> set_texts(const py::object& set) {
  if (py::isinstance<py::dict>(set)) {
    std::vector<std::string> out;
    for (auto item : py::cast<py::dict>(set))
      out.push_back(py::cast<std::string>(item.first) + "=" + num_text(py::cast<double>(item.second)));
    return out;
  }
  if (py::isinstance<py::str>(set)) return {py::cast<std::string>(set)};
  return py::cast<std::vector<std::string>>(set);
}

//! `jointdyn arm CONFIG --format json` (arm_module.cpp).
py::object arm(const std::string& config, const py::kwargs& kw);
//! fit_arm / validate_arm / excite: `jointdyn fit ARM_CONFIG`, `validate IDENTIFIED`, `excite` (arm_identify_module.cpp).
py::object fit_arm(const std::string& config, const py::object& data, const py::kwargs& kw);
py::object validate_arm(const std::string& identified, const py::object& data);
py::object excite(const std::string& config, const py::kwargs& kw);

}  // namespace jointdyn::python
