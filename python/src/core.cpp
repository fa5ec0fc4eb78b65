// python/src/core.cpp — the module swelldem._core: its exceptions and its JSON conversion.
#include "core.hpp"

#include <pybind11/stl.h>

#include "swelldem/error.hpp"

namespace swelldem::python {

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return py::none();
    case nlohmann::json::value_t::boolean: return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return py::int_(j.get<long long>());
    case nlohmann::json::value_t::number_unsigned: return py::int_(j.get<unsigned long long>());
    case nlohmann::json::value_t::number_float: return py::float_(j.get<double>());
    case nlohmann::json::value_t::string: return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list list;
      for (const auto& e : j) list.append(to_python(e));
      return py::object(std::move(list));
    }
    case nlohmann::json::value_t::object: {
      py::dict dict;
      for (const auto& [key, value] : j.items()) dict[py::str(key)] = to_python(value);
      return py::object(std::move(dict));
    }
    default: throw std::runtime_error("swelldem: a JSON value of no Python type");
  }
}

py::array_t<double> to_array(const std::vector<double>& values) {
  py::array_t<double> a(static_cast<py::ssize_t>(values.size()));
  std::copy(values.begin(), values.end(), a.mutable_data());
  return a;
}

namespace {

// swelldem.InputError(message, file, line, column) and swelldem.NumericalError(message), the
// classes of swelldem/_errors.py, for the library's two failures.
void translate_errors() {
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      const auto& w = e.where();
      const py::object type = py::module_::import("swelldem._errors").attr("InputError");
      const py::object error = type(e.what(), w.file.empty() ? py::object(py::none()) : py::str(w.file),
                                    w.line > 0 ? py::object(py::int_(w.line)) : py::none(),
                                    w.column > 0 ? py::object(py::int_(w.column)) : py::none(),
                                    w.column_name.empty() ? py::object(py::none()) : py::str(w.column_name));
      PyErr_SetObject(type.ptr(), error.ptr());
    } catch (const NumericalError& e) {
      const py::object type = py::module_::import("swelldem._errors").attr("NumericalError");
      PyErr_SetObject(type.ptr(), type(e.what()).ptr());
    }
  });
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "swelldem's library for Python (use the package swelldem, not this module)";
  m.attr("DATA_DIR") = SWELLDEM_DATA_DIR;
  m.attr("VERSION") = SWELLDEM_VERSION;
  translate_errors();
  bind_fit(m);
  bind_dem(m);
  bind_workflows(m);
  bind_infer(m);
}

}  // namespace swelldem::python
