// error.hpp — the two kinds of failure swelldem reports to a user.
//
// InputError: something in what the user gave us is wrong (a parameter, a file
// cell). It carries a location (file, line, column) when there is one, so the
// message can point at it. NumericalError: a computation could not produce a
// trustworthy number (a DEM blow-up, a rank-deficient fit). Both derive from
// std::runtime_error so the command line can print what() and exit non-zero.
#pragma once

#include <stdexcept>
#include <string>

namespace swelldem {

struct Location {
  std::string file;  // empty when the value did not come from a file
  long line = 0;     // 1-based; 0 = unknown
  long column = 0;   // 1-based; 0 = unknown
  std::string column_name;
};

class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message);
  InputError(const Location& where, const std::string& message);
  const Location& where() const { return where_; }

 private:
  Location where_;
};

class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "file:line:column (name): " prefix, leaving out the parts that are unknown.
std::string format_location(const Location& where);

}  // namespace swelldem
