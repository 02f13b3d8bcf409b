#include "raildyn/force/force_element.hpp"

#include <cmath>

#include "raildyn/model/errors.hpp"

namespace raildyn {

ForceElement::ForceElement(std::string name, std::vector<MarkerIndex> markers,
                           std::vector<std::string> output_names, std::vector<std::string> output_units,
                           std::vector<std::string> internal_state_names)
    : name_(std::move(name)), markers_(std::move(markers)), output_names_(std::move(output_names)),
      output_units_(std::move(output_units)), internal_state_names_(std::move(internal_state_names)) {
  if (name_.empty()) throw ModelError("force element: field 'name' is empty: expected a non-empty name");
  if (output_units_.size() != output_names_.size())
    throw ModelError("force element '" + name_ + "': one unit per output expected");
}

void ForceElement::CalcEquilibriumInternalStates(const ElementInput&, double* states) const {
  for (int i = 0; i < num_internal_states(); ++i) states[i] = 0.0;
}

void ForceElement::ThrowInvalid(const std::string& field, double value,
                                const std::string& expected) const {
  throw ModelError(InvalidField(kind(), name_, field, FormatNumber(value), expected));
}

void ForceElement::RequireNonNegative(const std::string& field, const Vector3& values) const {
  for (int i = 0; i < 3; ++i)
    if (!(std::isfinite(values[i]) && values[i] >= 0.0))
      ThrowInvalid(field + "[" + std::to_string(i) + "]", values[i], "a finite value >= 0");
}

}  // namespace raildyn
