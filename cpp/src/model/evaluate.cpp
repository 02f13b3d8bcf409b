#include "raildyn/model/evaluate.hpp"

#include "raildyn/model/errors.hpp"

namespace raildyn {

void CalcMarkerKinematics(const Model& model, const State& state, Workspace& ws) {
  const auto& markers = model.markers();
  for (size_t i = 0; i < markers.size(); ++i) {
    const Marker& mk = markers[i];
    MarkerKinematics& k = ws.marker_kinematics[i];
    if (mk.num_dofs == 0) {
      k.displacement.setZero();
      k.velocity.setZero();
      continue;
    }
    const auto j = model.MarkerJacobian(MarkerIndex(static_cast<int>(i)));
    k.displacement.noalias() = j * state.q.segment(mk.dof_offset, mk.num_dofs);
    k.velocity.noalias() = j * state.v.segment(mk.dof_offset, mk.num_dofs);
  }
}

ElementInput GatherElementInput(const Model& model, ForceElementIndex e, const State& state,
                                Workspace& ws) {
  const ForceElement& el = model.force_element(e);
  const auto& markers = el.markers();
  for (size_t i = 0; i < markers.size(); ++i)
    ws.local_kinematics[i] = ws.marker_kinematics[static_cast<size_t>(markers[i].value())];
  ElementInput in;
  in.time = state.time;
  in.markers = ws.local_kinematics.data();
  in.internal_states = state.s.data() + model.element_state_offset(e);
  return in;
}

void CalcForceElements(const Model& model, const State& state, Workspace& ws) {
  const auto& elements = model.force_elements();
  for (size_t e = 0; e < elements.size(); ++e) {
    const ForceElementIndex index(static_cast<int>(e));
    const ForceElement& el = *elements[e];
    ElementInput in;
    in.time = state.time;
    in.internal_states = state.s.data() + model.element_state_offset(index);
    // Markers of an element are read in place when they are contiguous in the workspace;
    // otherwise gathered into the local copy.
    const auto& markers = el.markers();
    bool contiguous = true;
    for (size_t i = 1; i < markers.size(); ++i)
      contiguous = contiguous && markers[i].value() == markers[0].value() + static_cast<int>(i);
    if (contiguous && !markers.empty()) {
      in.markers = &ws.marker_kinematics[static_cast<size_t>(markers[0].value())];
    } else {
      in = GatherElementInput(model, index, state, ws);
    }
    ElementOutput out;
    out.wrenches = &ws.element_wrenches[static_cast<size_t>(model.element_wrench_offset(index))];
    out.outputs = ws.element_outputs.data() + model.element_output_offset(index);
    out.internal_state_derivatives =
        ws.internal_state_derivatives.data() + model.element_state_offset(index);
    el.CalcForces(in, out);
  }
}

void CalcBodyForces(const Model& model, const State& state, Workspace& ws) {
  ws.f_bodies.setZero();
  for (const ModalCoordinates& mc : model.modal_coordinates()) {
    const int n = static_cast<int>(mc.stiffness.size());
    ws.f_bodies.segment(mc.offset, n) =
        -mc.stiffness.cwiseProduct(state.q.segment(mc.offset, n)) -
        mc.damping.cwiseProduct(state.v.segment(mc.offset, n));
  }
}

void CalcGeneralizedForces(const Model& model, const State& state, Workspace& ws) {
  ws.f_elements.setZero();
  const auto& elements = model.force_elements();
  for (size_t e = 0; e < elements.size(); ++e) {
    const auto& markers = elements[e]->markers();
    const int slot0 = model.element_wrench_offset(ForceElementIndex(static_cast<int>(e)));
    for (size_t i = 0; i < markers.size(); ++i) {
      const Marker& mk = model.marker(markers[i]);
      if (mk.num_dofs == 0) continue;
      const Vector6& w = ws.element_wrenches[static_cast<size_t>(slot0) + i];
      ws.f_elements.segment(mk.dof_offset, mk.num_dofs).noalias() +=
          model.MarkerJacobian(markers[i]).transpose() * w;
    }
  }
  CalcBodyForces(model, state, ws);
  ws.f_total = model.gravity_force() + ws.f_elements + ws.f_bodies;
}

void CalcAccelerations(const Model& model, Workspace& ws) {
  const auto& blocks = model.mass_blocks();
  for (size_t b = 0; b < blocks.size(); ++b) {
    const MassBlock& blk = blocks[b];
    if (blk.size == 1) {
      ws.accelerations[blk.offset] = model.InverseMassBlock(static_cast<int>(b))(0, 0) * ws.f_total[blk.offset];
    } else {
      ws.accelerations.segment(blk.offset, blk.size).noalias() =
          model.InverseMassBlock(static_cast<int>(b)) * ws.f_total.segment(blk.offset, blk.size);
    }
  }
}

void Evaluate(const Model& model, const State& state, Workspace& ws) {
  CalcMarkerKinematics(model, state, ws);
  CalcForceElements(model, state, ws);
  CalcGeneralizedForces(model, state, ws);
  CalcAccelerations(model, ws);
}

void CheckFiniteEvaluation(const Model& model, const State& state, const Workspace& ws) {
  if (ws.accelerations.allFinite() && ws.internal_state_derivatives.allFinite()) return;
  std::string culprit;
  for (size_t e = 0; e < model.force_elements().size() && culprit.empty(); ++e) {
    const ForceElementIndex index(static_cast<int>(e));
    const int slot0 = model.element_wrench_offset(index);
    for (size_t k = 0; k < model.force_element(index).markers().size(); ++k)
      if (!ws.element_wrenches[static_cast<size_t>(slot0) + k].allFinite()) {
        culprit = "; force element '" + model.force_element(index).name() + "' (" +
                  model.force_element(index).kind() + ") produced a non-finite wrench";
        break;
      }
  }
  for (int i = 0; i < ws.accelerations.size(); ++i)
    if (!std::isfinite(ws.accelerations[i]))
      throw DivergenceError(state.time, model.coordinate_owner(i),
                            "non-finite acceleration of " + model.coordinate_names()[static_cast<size_t>(i)] +
                                " = " + FormatNumber(ws.accelerations[i]) + " (coordinate " +
                                FormatNumber(state.q[i]) + ", velocity " + FormatNumber(state.v[i]) + ")" + culprit);
  for (int i = 0; i < ws.internal_state_derivatives.size(); ++i)
    if (!std::isfinite(ws.internal_state_derivatives[i]))
      throw DivergenceError(state.time, model.internal_state_owner(i),
                            "non-finite rate of internal state " +
                                model.internal_state_names()[static_cast<size_t>(i)] + " = " +
                                FormatNumber(ws.internal_state_derivatives[i]) + culprit);
}

double CalcKineticEnergy(const Model& model, const State& state) {
  double t = 0.0;
  const auto& bodies = model.bodies();
  for (size_t b = 0; b < bodies.size(); ++b) {
    const int off = model.body_offset(BodyIndex(static_cast<int>(b)));
    const int n = bodies[b].num_dofs();
    const auto v = state.v.segment(off, n);
    t += 0.5 * v.dot(bodies[b].MassMatrix() * v);
  }
  return t;
}

double CalcPotentialEnergy(const Model& model, const State& state, Workspace& ws) {
  CalcMarkerKinematics(model, state, ws);
  double v = -model.gravity_force().dot(state.q);  // z downward: V_g = -m g z
  for (const ModalCoordinates& mc : model.modal_coordinates()) {
    const int n = static_cast<int>(mc.stiffness.size());
    v += 0.5 * mc.stiffness.dot(state.q.segment(mc.offset, n).cwiseAbs2());
  }
  for (size_t e = 0; e < model.force_elements().size(); ++e) {
    const ForceElementIndex index(static_cast<int>(e));
    v += model.force_element(index).CalcPotentialEnergy(GatherElementInput(model, index, state, ws));
  }
  return v;
}

double CalcNonConservativePower(const Model& model, const State& state, Workspace& ws) {
  CalcMarkerKinematics(model, state, ws);
  double p = 0.0;
  for (const ModalCoordinates& mc : model.modal_coordinates()) {
    const int n = static_cast<int>(mc.stiffness.size());
    p -= mc.damping.dot(state.v.segment(mc.offset, n).cwiseAbs2());
  }
  for (size_t e = 0; e < model.force_elements().size(); ++e) {
    const ForceElementIndex index(static_cast<int>(e));
    p += model.force_element(index).CalcPower(GatherElementInput(model, index, state, ws));
  }
  return p;
}

Vector6 MarkerAcceleration(const Model& model, MarkerIndex marker, const Workspace& ws) {
  const Marker& mk = model.marker(marker);
  if (mk.num_dofs == 0) return Vector6::Zero();
  return model.MarkerJacobian(marker) * ws.accelerations.segment(mk.dof_offset, mk.num_dofs);
}

}  // namespace raildyn
