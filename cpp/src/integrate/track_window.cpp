#include "raildyn/integrate/track_window.hpp"

#include <cmath>

#include "raildyn/model/errors.hpp"

namespace raildyn {

void ValidateTrackWindow(const Model& model, const TrackWindow& w) {
  if (!w.enabled()) return;
  auto bad = [](const std::string& field, const std::string& value, const std::string& expected) {
    throw ModelError(InvalidField("track window", "window", field, value, expected));
  };
  if (!std::isfinite(w.period)) bad("period", FormatNumber(w.period), "a finite period > 0 m");
  if (static_cast<int>(w.from.size()) != model.num_coordinates())
    bad("from", std::to_string(w.from.size()) + " entries", std::to_string(model.num_coordinates()) + ", one per coordinate");
  for (size_t i = 0; i < w.from.size(); ++i)
    if (w.from[i] < 0 || w.from[i] >= model.num_coordinates())
      bad("from[" + std::to_string(i) + "]", std::to_string(w.from[i]), "a coordinate index");
  if (!w.from_states.empty() && static_cast<int>(w.from_states.size()) != model.num_internal_states())
    bad("from_states", std::to_string(w.from_states.size()) + " entries", "one per internal state, or none");
  for (size_t i = 0; i < w.from_states.size(); ++i)
    if (w.from_states[i] < 0 || w.from_states[i] >= model.num_internal_states())
      bad("from_states[" + std::to_string(i) + "]", std::to_string(w.from_states[i]), "an internal state index");
  if (w.trigger_marker < 0 || w.trigger_marker >= static_cast<int>(model.markers().size()) ||
      model.markers()[static_cast<size_t>(w.trigger_marker)].moving < 0)
    bad("trigger_marker", std::to_string(w.trigger_marker), "the index of a moving marker");
  if (!std::isfinite(w.trigger_x)) bad("trigger_x", FormatNumber(w.trigger_x), "a finite position in m");
}

int TrackShiftsDue(const Model& model, const TrackWindow& w, const State& state) {
  if (!w.enabled()) return 0;
  const Marker& mk = model.markers()[static_cast<size_t>(w.trigger_marker)];
  const MovingMarker& mm = model.moving_markers()[static_cast<size_t>(mk.moving)];
  const double x = mm.x0 + model.TravelledDistance(state.time) - state.track_shift;
  if (x < w.trigger_x) return 0;
  return 1 + static_cast<int>(std::floor((x - w.trigger_x) / w.period));
}

void ShiftCoordinates(const TrackWindow& w, int shifts, VectorX& values, VectorX& scratch) {
  for (int k = 0; k < shifts; ++k) {
    scratch = values;  // sized once; no allocation after the first shift
    for (size_t i = 0; i < w.from.size(); ++i) values[static_cast<Eigen::Index>(i)] = scratch[w.from[i]];
  }
}

void ShiftInternalStates(const TrackWindow& w, int shifts, VectorX& values, VectorX& scratch) {
  if (w.from_states.empty()) return;
  for (int k = 0; k < shifts; ++k) {
    scratch = values;
    for (size_t i = 0; i < w.from_states.size(); ++i) values[static_cast<Eigen::Index>(i)] = scratch[w.from_states[i]];
  }
}

void ShiftState(const TrackWindow& w, int shifts, State& state, VectorX& scratch) {
  if (shifts <= 0) return;
  ShiftCoordinates(w, shifts, state.q, scratch);
  ShiftCoordinates(w, shifts, state.v, scratch);
  ShiftInternalStates(w, shifts, state.s, scratch);
  state.track_shift += shifts * w.period;
}

}  // namespace raildyn
