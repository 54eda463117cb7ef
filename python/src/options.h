#pragma once

// Option structs as keyword arguments: each field of a C++ options struct is
// one keyword with the struct's own default; unknown keywords are refused
// with the list of known ones. The docstring lines come from the same table.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <functional>
#include <string>
#include <vector>

#include "monosl/core/error.h"

namespace monosl::python {

namespace py = pybind11;

template <typename Options>
struct Field {
  std::string name;
  std::string doc;
  std::function<void(Options&, const py::handle&)> set;
  std::function<py::object(const Options&)> get;
};

// A plain field: its Python value casts to the member's type.
#define MONOSL_FIELD(Options, member, doc)                                                                        \
  ::monosl::python::Field<Options> {                                                                             \
    #member, doc, [](Options& o, const py::handle& v) { o.member = v.cast<std::decay_t<decltype(o.member)>>(); }, \
        [](const Options& o) { return py::cast(o.member); }                                                       \
  }

// A field whose keyword differs from the member's name (a member of a member).
#define MONOSL_NAMED_FIELD(Options, name, member, doc)                                                           \
  ::monosl::python::Field<Options> {                                                                             \
    name, doc, [](Options& o, const py::handle& v) { o.member = v.cast<std::decay_t<decltype(o.member)>>(); },   \
        [](const Options& o) { return py::cast(o.member); }                                                       \
  }

// Sets the fields named in `kwargs`; throws monosl::Error for an unknown
// name or a value of the wrong type, naming `what`.
template <typename Options>
void ApplyOptions(const py::dict& kwargs, const std::vector<Field<Options>>& fields, const std::string& what, Options* options) {
  for (const auto& item : kwargs) {
    const std::string name = py::str(item.first);
    const Field<Options>* field = nullptr;
    for (const Field<Options>& f : fields) field = f.name == name ? &f : field;
    if (!field) {
      std::string known;
      for (const Field<Options>& f : fields) known += (known.empty() ? "" : ", ") + f.name;
      throw Error(what + ": no option '" + name + "'; the options are " + known);
    }
    try {
      field->set(*options, item.second);
    } catch (const py::cast_error&) {
      throw Error(what + ": option '" + name + "' cannot be " + std::string(py::str(py::repr(item.second))) + " (" + field->doc + ")");
    }
  }
}

// "name=default: doc" lines for a docstring.
template <typename Options>
std::string OptionsDoc(const std::vector<Field<Options>>& fields) {
  const Options defaults;
  std::string out;
  for (const Field<Options>& f : fields) {
    out += "    " + f.name + "=" + std::string(py::str(py::repr(f.get(defaults)))) + ": " + f.doc + "\n";
  }
  return out;
}

}  // namespace monosl::python
