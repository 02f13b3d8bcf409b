#pragma once
/// @file
/// Exceptions of the raildyn core. Each message names the element, the field, the value and what
/// was expected, so that a user can correct a case file without reading the source.
#include <stdexcept>
#include <string>

namespace raildyn {

/// Invalid model input: a bad parameter, an unknown name, an inconsistent set-up.
class ModelError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A run whose state became non-finite. Carries the time and the component at fault.
class DivergenceError : public std::runtime_error {
 public:
  DivergenceError(double time, std::string component, const std::string& detail);
  double time() const { return time_; }
  const std::string& component() const { return component_; }

 private:
  double time_;
  std::string component_;
};

/// A numerical solver that failed (SUNDIALS return code, Newton not converged, singular matrix).
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "element 'k1': field 'stiffness[2]' = -3 is invalid: expected a value >= 0".
std::string InvalidField(const std::string& kind, const std::string& element, const std::string& field,
                         const std::string& value, const std::string& expected);
std::string FormatNumber(double value);

}  // namespace raildyn
