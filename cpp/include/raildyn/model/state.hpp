#pragma once
/// @file
/// State of a model: kept apart from the (immutable) Model. Flat vectors addressed through the
/// per-component offsets that Model::Finalize computed.
#include "raildyn/model/types.hpp"

namespace raildyn {

struct State {
  double time = 0.0;
  VectorX q;  // generalised coordinates, Model::num_coordinates()
  VectorX v;  // generalised velocities dq/dt, Model::num_coordinates()
  VectorX s;  // internal states of force elements, Model::num_internal_states()
  double track_shift = 0.0;  // distance the travelling track window has advanced [m]
};

}  // namespace raildyn
