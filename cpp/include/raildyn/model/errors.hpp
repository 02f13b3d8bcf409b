#pragma once
/// @file
/// Exceptions of the raildyn core. Each message names the element, the field, the value and what
/// was expected, so that a user can correct a case file without reading the source.
///
///   ModelError        invalid input, found before the run starts (a bad parameter, an unknown name,
///                     a start outside the contact table)
///   StateRangeError   a ModelError for a state outside the range where a component is defined (a
///                     wheelset beyond its contact table, a non-finite input to the creep law): before
///                     a run (equilibrium, linearisation, the start) the input is invalid; inside a run
///                     the run driver turns it into a DivergenceError, since the state ran away
///   SolverError       a numerical solver that failed
///   DivergenceError   a SolverError: a run whose state became non-finite or ran away, with the
///                     time, the component, the offending values and a hint
#include <stdexcept>
#include <string>
#include <vector>

namespace raildyn {

/// One named value of a state at a failure ("wheelset_1.z" = 3.2e7).
struct StateValue {
  std::string name;
  double value = 0.0;
};
using StateValues = std::vector<StateValue>;

/// Invalid model input: a bad parameter, an unknown name, an inconsistent set-up.
class ModelError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A component's state outside the range where the component is defined. A ModelError (before a
/// run the input is invalid); Simulation::Run turns one raised after the start into a
/// DivergenceError with the same time, component and values.
/// what() = context + detail, e.g. "wheel-rail contact 'c1': at t = 0.2 s " + "the lateral shift
/// 7 mm is outside its contact table (-6 to 6 mm): ...".
class StateRangeError : public ModelError {
 public:
  StateRangeError(double time, std::string component, const std::string& context, std::string detail,
                  StateValues state);
  double time() const { return time_; }
  const std::string& component() const { return component_; }
  const std::string& detail() const { return detail_; }
  const StateValues& state() const { return state_; }

 private:
  double time_;
  std::string component_;
  std::string detail_;
  StateValues state_;
};

/// A numerical solver that failed (SUNDIALS return code, Newton not converged, singular matrix).
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A run whose state became non-finite or ran away. Carries the time, the component at fault
/// (a body, a structure, a force element), the offending values and a hint (e.g. the step
/// against the stable step of the fastest mode; empty until the run driver adds it).
/// what(): "run diverged at t = <time> s in component '<component>': <detail>[; hint: <hint>]".
class DivergenceError : public SolverError {
 public:
  DivergenceError(double time, std::string component, const std::string& detail, StateValues state = {},
                  std::string hint = {});
  double time() const { return time_; }
  const std::string& component() const { return component_; }
  const std::string& detail() const { return detail_; }
  const StateValues& state() const { return state_; }
  const std::string& hint() const { return hint_; }
  /// The same error with `hint`.
  DivergenceError WithHint(std::string hint) const;

 private:
  double time_;
  std::string component_;
  std::string detail_;
  StateValues state_;
  std::string hint_;
};

/// "element 'k1': field 'stiffness[2]' = -3 is invalid: expected a value >= 0".
std::string InvalidField(const std::string& kind, const std::string& element, const std::string& field,
                         const std::string& value, const std::string& expected);
std::string FormatNumber(double value);

}  // namespace raildyn
