#pragma once
/// @file
/// The travelling track window: the modelled track section moves with the vehicle by whole
/// support periods, so a run of any length uses the memory and the cost per step of a short one.
/// A shift relabels the state: coordinate c takes the value of from[c], the coordinate one period
/// ahead (the front period keeps its own values: the periodic extension of the undisturbed track),
/// and the track shift grows by one period, so moving markers fall back by a period in the window
/// (x_window = x0 + V t - track_shift). A shift is due when the trigger marker's window position
/// passes trigger_x. The window's ends must be far enough from the loads not to disturb them;
/// the verification manual checks that against a long fixed track.
#include <vector>

#include "raildyn/model/model.hpp"

namespace raildyn {

struct TrackWindow {
  double period = 0.0;          ///< [m]; 0: no window
  std::vector<int> from;        ///< per coordinate: the coordinate whose value it takes at a shift
  std::vector<int> from_states; ///< per internal state, likewise (empty: identity)
  int trigger_marker = -1;      ///< marker (a moving one) whose window position triggers shifts
  double trigger_x = 0.0;       ///< [m]
  bool enabled() const { return period > 0.0; }
};

/// Throws ModelError naming the field: sizes, indices, a trigger that is not a moving marker.
void ValidateTrackWindow(const Model& model, const TrackWindow& window);
/// Number of whole periods due at `state` (0 if none).
int TrackShiftsDue(const Model& model, const TrackWindow& window, const State& state);
/// Applies `shifts` shifts to a vector laid out as q (or v, or an acceleration).
void ShiftCoordinates(const TrackWindow& window, int shifts, VectorX& values, VectorX& scratch);
/// Applies `shifts` shifts to a vector laid out as s (or ds/dt).
void ShiftInternalStates(const TrackWindow& window, int shifts, VectorX& values, VectorX& scratch);
/// Applies `shifts` shifts to the whole state (q, v, s, track_shift).
void ShiftState(const TrackWindow& window, int shifts, State& state, VectorX& scratch);

}  // namespace raildyn
