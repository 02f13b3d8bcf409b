#pragma once
/// @file
/// Typed handles: a BodyIndex cannot be passed where a MarkerIndex is expected.
#include <cstdint>

namespace raildyn {

template <class Tag>
class TypedIndex {
 public:
  constexpr TypedIndex() = default;
  constexpr explicit TypedIndex(int value) : value_(value) {}
  constexpr int value() const { return value_; }
  constexpr bool is_valid() const { return value_ >= 0; }
  constexpr bool operator==(TypedIndex other) const { return value_ == other.value_; }
  constexpr bool operator!=(TypedIndex other) const { return value_ != other.value_; }

 private:
  int value_ = -1;
};

using BodyIndex = TypedIndex<struct BodyTag>;
using MarkerIndex = TypedIndex<struct MarkerTag>;
using ForceElementIndex = TypedIndex<struct ForceElementTag>;
using StructureIndex = TypedIndex<struct StructureTag>;

}  // namespace raildyn
