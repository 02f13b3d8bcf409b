#pragma once
/// @file
/// Named output channels, declared when a run is set up and sampled at the output rate.
///   quantity              target                 component
///   "displacement"        marker name            x, y, z, roll, pitch, yaw
///   "velocity"            marker name            as above
///   "acceleration"        marker name            as above
///   "force"               force element name     one of the element's outputs (e.g. fz)
///   "coordinate"          coordinate "body.dof"  (none)
///   "coordinate_rate"     coordinate             (none)
///   "coordinate_acceleration" coordinate         (none)
///   "internal_state"      "element.state"        (none)
///   "energy"              (none)                 kinetic, potential, nonconservative_power
/// A channel is one scalar; its unit and description are derived from what it measures.
#include <string>
#include <vector>

#include "raildyn/model/model.hpp"

namespace raildyn {

struct SensorSpec {
  std::string name;
  std::string quantity;
  std::string target;
  std::string component;
};

enum class SensorKind {
  kMarkerDisplacement,
  kMarkerVelocity,
  kMarkerAcceleration,
  kElementOutput,
  kCoordinate,
  kCoordinateRate,
  kCoordinateAcceleration,
  kInternalState,
  kKineticEnergy,
  kPotentialEnergy,
  kNonConservativePower,
};

struct Sensor {
  std::string name;
  SensorKind kind;
  int index = 0;      ///< marker, element output slot, coordinate or internal state
  int component = 0;  ///< 0..5 for marker motion
  int element = -1;   ///< the force element of an element output
  std::string unit;
  std::string description;
};

/// Resolves names against the model; throws ModelError naming the sensor, field and value.
Sensor ResolveSensor(const Model& model, const SensorSpec& spec);
std::vector<Sensor> ResolveSensors(const Model& model, const std::vector<SensorSpec>& specs);

/// Samples every sensor at `state` into row[0 .. sensors.size()). Evaluates what the sensors
/// read: the kinematics of the markers, the force elements they read (each once per sample when
/// its channels are adjacent; every dynamic element for the energy channels), and for acceleration channels the
/// whole evaluation (EvaluationScope::kDynamics) unless `accelerations` gives the coordinates'
/// accelerations at `state` (an integrator's own, Integrator::accelerations()); so the cost
/// follows the channels.
void SampleSensors(const Model& model, const std::vector<Sensor>& sensors, const State& state,
                   Workspace& ws, double* row, const VectorX* accelerations = nullptr);

}  // namespace raildyn
