#include "raildyn/io/sensor.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "raildyn/model/errors.hpp"
#include "raildyn/model/evaluate.hpp"

namespace raildyn {
namespace {

const std::array<const char*, 6> kMotion = {"x", "y", "z", "roll", "pitch", "yaw"};

[[noreturn]] void Bad(const SensorSpec& spec, const std::string& field, const std::string& value,
                      const std::string& expected) {
  throw ModelError(InvalidField("sensor", spec.name, field, "'" + value + "'", expected));
}

std::string CoordinateUnit(const Model& model, int i, const std::string& base) {
  // base: "" (displacement), "/s", "/s^2"
  for (size_t s = 0; s < model.structures().size(); ++s) {
    const Structure& st = model.structures()[s];
    const int local = i - model.structure_offset(StructureIndex(static_cast<int>(s)));
    if (local < 0 || local >= st.num_dofs()) continue;
    for (const StructureNode& node : st.nodes())
      for (int c = 0; c < 6; ++c)
        if (node.coordinates[static_cast<size_t>(c)] == local) return (c < 3 ? "m" : "rad") + base;
    return base.empty() ? "1" : "1" + base;
  }
  const std::string& name = model.coordinate_names()[static_cast<size_t>(i)];
  const std::string dof = name.substr(name.rfind('.') + 1);
  const int idx = static_cast<int>(std::find(kMotion.begin(), kMotion.end(), dof) - kMotion.begin());
  if (idx < 3) return "m" + base;
  if (idx < 6) return "rad" + base;
  return "m kg^0.5" + base;  // mass-normalised modal coordinate
}

}  // namespace

static void SampleEnergies(const Model& model, const std::vector<Sensor>& sensors, const State& state,
                           Workspace& ws, double* row);

Sensor ResolveSensor(const Model& model, const SensorSpec& spec) {
  if (spec.name.empty()) throw ModelError("sensor: field 'name' is empty: expected a channel name");
  Sensor s;
  s.name = spec.name;
  const std::string& q = spec.quantity;
  auto lookup = [&](auto&& find) {
    try {
      return find();
    } catch (const ModelError& e) {
      throw ModelError("sensor '" + spec.name + "': field 'target': " + e.what());
    }
  };
  if (q == "displacement" || q == "velocity" || q == "acceleration") {
    s.index = lookup([&] { return model.FindMarker(spec.target).value(); });
    const auto it = std::find(kMotion.begin(), kMotion.end(), spec.component);
    if (it == kMotion.end()) Bad(spec, "component", spec.component, "one of x, y, z, roll, pitch, yaw");
    s.component = static_cast<int>(it - kMotion.begin());
    const bool rot = s.component >= 3;
    const std::string base = rot ? "rad" : "m";
    if (q == "displacement") {
      s.kind = SensorKind::kMarkerDisplacement;
      s.unit = base;
    } else if (q == "velocity") {
      s.kind = SensorKind::kMarkerVelocity;
      s.unit = base + "/s";
    } else {
      s.kind = SensorKind::kMarkerAcceleration;
      s.unit = base + "/s^2";
    }
    s.description = q + " of marker '" + spec.target + "' along " + spec.component;
  } else if (q == "force") {
    const ForceElementIndex e = lookup([&] { return model.FindForceElement(spec.target); });
    const ForceElement& el = model.force_element(e);
    const auto& names = el.output_names();
    const auto it = std::find(names.begin(), names.end(), spec.component);
    if (it == names.end()) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      Bad(spec, "component", spec.component, "an output of " + el.kind() + " '" + el.name() + "': " + known);
    }
    const int k = static_cast<int>(it - names.begin());
    s.kind = SensorKind::kElementOutput;
    s.index = model.element_output_offset(e) + k;
    s.element = e.value();
    s.unit = el.output_units()[static_cast<size_t>(k)];
    s.description = spec.component + " of " + el.kind() + " '" + el.name() + "'";
  } else if (q == "coordinate" || q == "coordinate_rate" || q == "coordinate_acceleration") {
    s.index = lookup([&] { return model.FindCoordinate(spec.target); });
    if (q == "coordinate") {
      s.kind = SensorKind::kCoordinate;
      s.unit = CoordinateUnit(model, s.index, "");
    } else if (q == "coordinate_rate") {
      s.kind = SensorKind::kCoordinateRate;
      s.unit = CoordinateUnit(model, s.index, "/s");
    } else {
      s.kind = SensorKind::kCoordinateAcceleration;
      s.unit = CoordinateUnit(model, s.index, "/s^2");
    }
    s.description = q + " " + spec.target;
  } else if (q == "internal_state") {
    s.index = lookup([&] { return model.FindInternalState(spec.target); });
    s.kind = SensorKind::kInternalState;
    s.unit = "";
    s.description = "internal state " + spec.target;
  } else if (q == "energy") {
    if (spec.component == "kinetic") {
      s.kind = SensorKind::kKineticEnergy;
      s.unit = "J";
    } else if (spec.component == "potential") {
      s.kind = SensorKind::kPotentialEnergy;
      s.unit = "J";
    } else if (spec.component == "nonconservative_power") {
      s.kind = SensorKind::kNonConservativePower;
      s.unit = "W";
    } else {
      Bad(spec, "component", spec.component, "kinetic, potential or nonconservative_power");
    }
    s.description = spec.component + " of the whole model";
  } else {
    Bad(spec, "quantity", q,
        "one of displacement, velocity, acceleration, force, coordinate, coordinate_rate, "
        "coordinate_acceleration, internal_state, energy");
  }
  return s;
}

std::vector<Sensor> ResolveSensors(const Model& model, const std::vector<SensorSpec>& specs) {
  std::vector<Sensor> sensors;
  for (const SensorSpec& spec : specs) {
    for (const Sensor& other : sensors)
      if (other.name == spec.name)
        throw ModelError("sensor '" + spec.name + "': field 'name' is already used: expected unique channel names");
    sensors.push_back(ResolveSensor(model, spec));
  }
  return sensors;
}

void SampleSensors(const Model& model, const std::vector<Sensor>& sensors, const State& state,
                   Workspace& ws, double* row, const VectorX* given) {
  // the whole evaluation only when a sensor reads accelerations that are not given; otherwise the
  // markers and the elements the sensors read, one by one (every dynamic element only for the
  // energy channels), not the generalised forces and the mass solves
  bool accelerations = false;
  for (const Sensor& s : sensors)
    accelerations = accelerations || s.kind == SensorKind::kMarkerAcceleration ||
                    s.kind == SensorKind::kCoordinateAcceleration;
  if (given && given->size() != model.num_coordinates()) given = nullptr;
  bool energies = false;
  for (const Sensor& s : sensors)
    energies = energies || s.kind == SensorKind::kKineticEnergy || s.kind == SensorKind::kPotentialEnergy ||
               s.kind == SensorKind::kNonConservativePower;
  const AssembledLinearForces& lf = model.linear_forces();
  // each element a sensor reads evaluated on its own (its markers, then the element), unless the
  // whole evaluation or, for the energy channels, every dynamic element is needed anyway
  bool own = true;
  if (accelerations && !given) {
    Evaluate(model, state, ws, EvaluationScope::kDynamics);
    CheckFiniteEvaluation(model, state, ws);
    own = false;
  } else {
    model.CheckFinite(state);  // a non-finite state is named by its component, not by a sensor
    if (energies) {
      for (int i : lf.dynamic_markers) CalcMarkerKinematics(model, MarkerIndex(i), state, ws);
      CalcForceElements(model, state, ws, EvaluationScope::kDynamics);
      own = false;
    }
    if (accelerations) ws.accelerations = *given;  // same size: no allocation
  }
  int last = -1;  // the element evaluated last (an element's channels are adjacent: Q, then Y)
  for (const Sensor& s : sensors) {
    if (s.kind == SensorKind::kMarkerAcceleration && given) {
      CalcMarkerKinematics(model, MarkerIndex(s.index), state, ws);  // its Jacobian now
    } else if (s.kind == SensorKind::kMarkerDisplacement || s.kind == SensorKind::kMarkerVelocity) {
      CalcMarkerKinematics(model, MarkerIndex(s.index), state, ws);
    } else if (s.kind == SensorKind::kElementOutput && s.element != last &&
               (own || lf.assembled[static_cast<size_t>(s.element)])) {
      const ForceElementIndex e(s.element);
      for (MarkerIndex m : model.force_element(e).markers()) CalcMarkerKinematics(model, m, state, ws);
      CalcForceElement(model, e, state, ws);
      last = s.element;
    }
  }
  bool energy = false;
  for (size_t i = 0; i < sensors.size(); ++i) {
    const Sensor& s = sensors[i];
    double value = 0.0;
    switch (s.kind) {
      case SensorKind::kMarkerDisplacement:
        value = ws.marker_kinematics[static_cast<size_t>(s.index)].displacement[s.component];
        break;
      case SensorKind::kMarkerVelocity:
        value = ws.marker_kinematics[static_cast<size_t>(s.index)].velocity[s.component];
        break;
      case SensorKind::kMarkerAcceleration:
        value = MarkerAcceleration(model, MarkerIndex(s.index), ws)[s.component];
        break;
      case SensorKind::kElementOutput:
        value = ws.element_outputs[s.index];
        break;
      case SensorKind::kCoordinate:
        value = state.q[s.index];
        break;
      case SensorKind::kCoordinateRate:
        value = state.v[s.index];
        break;
      case SensorKind::kCoordinateAcceleration:
        value = ws.accelerations[s.index];
        break;
      case SensorKind::kInternalState:
        value = state.s[s.index];
        break;
      default:
        energy = true;
        continue;
    }
    row[i] = value;
  }
  if (energy) SampleEnergies(model, sensors, state, ws, row);
  for (size_t i = 0; i < sensors.size(); ++i)
    if (!std::isfinite(row[i])) {
      if (!accelerations || given) {  // name the component whose acceleration overflowed, if one did
        Evaluate(model, state, ws, EvaluationScope::kDynamics);
        CheckFiniteEvaluation(model, state, ws);
      }
      throw DivergenceError(state.time, "sensor '" + sensors[i].name + "'",
                            "non-finite value " + FormatNumber(row[i]) + " of " + sensors[i].description);
    }
}

static void SampleEnergies(const Model& model, const std::vector<Sensor>& sensors, const State& state,
                           Workspace& ws, double* row) {
  // Energy channels last: they re-run the kinematics stage.
  for (size_t i = 0; i < sensors.size(); ++i) {
    switch (sensors[i].kind) {
      case SensorKind::kKineticEnergy:
        row[i] = CalcKineticEnergy(model, state);
        break;
      case SensorKind::kPotentialEnergy:
        row[i] = CalcPotentialEnergy(model, state, ws);
        break;
      case SensorKind::kNonConservativePower:
        row[i] = CalcNonConservativePower(model, state, ws);
        break;
      default:
        break;
    }
  }
}

}  // namespace raildyn
