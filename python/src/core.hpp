// python/src/core.hpp — what every binding of the Python module shares.
//
// The module is bindings only: each function turns Python arguments into the library's options,
// calls the same library functions the command line calls, and turns the typed result (or the
// report layer's JSON) into Python objects. Two things are the module's own:
//  - LibraryCall runs a library call off the Python thread, with the GIL released, so that other
//    Python threads (another simulation, a notebook's UI) go on meanwhile. The calling thread
//    waits in short slices and asks Python for pending signals between them (Ctrl-C); a signal,
//    or an exception raised by the user's progress callback, asks the call to stop at its next
//    checkpoint (a progress hook of the library), which throws Interrupted. The call unwinds as
//    on any error (staged output removed by its owner), and the Python exception is raised.
//  - to_python turns a JSON value (the report layer's summaries) into dicts, lists and numbers,
//    doubles bit for bit.
#pragma once

#include <atomic>
#include <chrono>
#include <exception>
#include <future>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "swelldem/compare/compare.hpp"
#include "swelldem/workflow/option_words.hpp"

namespace swelldem::python {

namespace py = pybind11;

// Thrown at a checkpoint once a stop was asked for; never reaches Python.
struct Interrupted {};

class LibraryCall {
 public:
  // Throws Interrupted once a stop was asked for. Any thread, without the GIL.
  void checkpoint() const {
    if (stop_.load(std::memory_order_relaxed)) throw Interrupted{};
  }
  // checkpoint(), then callback(args...) under the GIL unless the callback is None. An exception
  // the callback raises stops the call and is raised in its place.
  template <class... Args>
  void report(const py::object& callback, Args... args) {
    checkpoint();
    if (callback.is_none()) return;
    py::gil_scoped_acquire gil;
    try {
      callback(args...);
    } catch (py::error_already_set& e) {
      python_error_ = std::move(e);
      stop_ = true;
      throw Interrupted{};
    }
  }

  // Runs work() on its own thread with the GIL released; called with the GIL held.
  template <class Work>
  auto operator()(Work&& work) -> decltype(work()) {
    using Result = decltype(work());
    std::packaged_task<Result()> task(std::forward<Work>(work));
    auto done = task.get_future();
    {
      py::gil_scoped_release release;
      std::thread worker(std::move(task));
      while (done.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) poll_signals();
      worker.join();
    }
    if (python_error_) throw std::move(*python_error_);
    return done.get();  // rethrows the library's exception, translated for Python
  }

 private:
  void poll_signals() {
    py::gil_scoped_acquire gil;
    if (stop_ || PyErr_CheckSignals() == 0) return;
    python_error_.emplace();  // takes the KeyboardInterrupt (or whatever the handler raised)
    stop_ = true;
  }

  std::atomic<bool> stop_{false};
  std::optional<py::error_already_set> python_error_;
};

py::object to_python(const nlohmann::json& j);
// A numpy array (a copy) of `values`.
py::array_t<double> to_array(const std::vector<double>& values);

// Options passed from the Python layer as a dict of what the caller gave (None left out).
template <class T>
T option(const py::dict& options, const char* key, T fallback) {
  return options.contains(key) ? options[key].cast<T>() : fallback;
}
template <class T>
std::optional<T> optional_option(const py::dict& options, const char* key) {
  if (!options.contains(key) || options[key].is_none()) return std::nullopt;
  return options[key].cast<T>();
}

// The fit's options and a lab file's reading options under their command line names (with `_`;
// the reading options of a second file prefixed, e.g. "measured_").
FitWords fit_words(const py::dict& options);
// The compression records' options (contact, contact_sd, baseline_readings, at_break, cyclic, cycle_tolerance).
RecordWords record_words(const py::dict& options);
ReadWords read_words(const py::dict& options, const std::string& prefix);
// A measured logger file's t0_h (hours) and h0_mm (mm), in SI, checked as the command checks them.
LoggerOptions logger_options(const py::dict& options);

void bind_fit(py::module_& m);
void bind_dem(py::module_& m);
void bind_workflows(py::module_& m);
void bind_infer(py::module_& m);

}  // namespace swelldem::python
