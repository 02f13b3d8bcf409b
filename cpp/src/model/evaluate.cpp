#include "raildyn/model/evaluate.hpp"

#include <chrono>

#include "raildyn/model/errors.hpp"

namespace raildyn {

namespace {

void CalcMovingMarkerKinematics(const Model& model, const Marker& mk, const State& state, Workspace& ws,
                                MarkerKinematics& k) {
  const MovingMarker& mm = model.moving_markers()[static_cast<size_t>(mk.moving)];
  const Structure& s = model.structure(mm.structure);
  const double speed = model.TravelSpeed(state.time);
  const double x = mm.x0 + model.TravelledDistance(state.time) - state.track_shift;
  LinePoint point;
  if (!s.LocateOnLine(x, point))
    throw ModelError("marker '" + mk.name + "': at t = " + FormatNumber(state.time) + " s it is at x = " +
                     FormatNumber(x) + " m, off structure '" + s.name() + "' (" + FormatNumber(s.line().x[0]) +
                     " to " + FormatNumber(s.line().x[s.line().x.size() - 1]) +
                     " m): expected a run that keeps moving markers on their structure");
  const int first = model.structure_offset(mm.structure) + point.first;
  // The element's coordinates padded to the fixed maximum (the Jacobian's extra columns are zero):
  // fixed-size products, no allocation whatever the layout.
  Eigen::Matrix<double, kLineMaxColumns, 1> q = Eigen::Matrix<double, kLineMaxColumns, 1>::Zero(), v = q;
  q.head(point.columns) = state.q.segment(first, point.columns);
  v.head(point.columns) = state.v.segment(first, point.columns);
  k.displacement.noalias() = point.jacobian * q;
  const size_t m = static_cast<size_t>(mk.moving);
  ws.moving_first[m] = first;
  ws.moving_columns[m] = point.columns;
  ws.moving_jacobians[m] = point.jacobian;
  ws.moving_convection[m] = speed * point.slope;
  k.velocity.noalias() = point.jacobian * v + ws.moving_convection[m] * q;
}

// The marker Jacobians are 6 x n column-major blocks: products are sums of fixed-size 6-vectors,
// which Eigen vectorises whatever n is (1 for a chain mass, 6 + modes for a carbody).
void CalcOneMarker(const Model& model, size_t i, const State& state, Workspace& ws) {
  const Marker& mk = model.markers()[i];
  MarkerKinematics& k = ws.marker_kinematics[i];
  k.displacement.setZero();
  k.velocity.setZero();
  if (mk.moving >= 0) {
    CalcMovingMarkerKinematics(model, mk, state, ws, k);
    return;
  }
  const double* j = model.jacobian_data() + mk.jacobian_offset;
  const double* q = state.q.data();
  const double* v = state.v.data();
  for (int c = 0; c < mk.num_dofs; ++c) {
    const Eigen::Map<const Vector6> column(j + 6 * c);
    k.displacement += column * q[mk.dof_offset + c];
    k.velocity += column * v[mk.dof_offset + c];
  }
}

}  // namespace

void CalcMarkerKinematics(const Model& model, const State& state, Workspace& ws) {
  for (size_t i = 0; i < model.markers().size(); ++i) CalcOneMarker(model, i, state, ws);
}

ElementInput GatherElementInput(const Model& model, ForceElementIndex e, const State& state,
                                Workspace& ws) {
  const ForceElement& el = model.force_element(e);
  const auto& markers = el.markers();
  for (size_t i = 0; i < markers.size(); ++i)
    ws.local_kinematics[i] = ws.marker_kinematics[static_cast<size_t>(markers[i].value())];
  ElementInput in;
  in.time = state.time;
  in.travel = model.travel();
  in.irregularity_scale = ws.irregularity_scale;
  in.markers = ws.local_kinematics.data();
  in.internal_states = state.s.data() + model.element_state_offset(e);
  return in;
}

namespace {

void CalcOneElement(const Model& model, size_t e, const State& state, Workspace& ws) {
  const ForceElementIndex index(static_cast<int>(e));
  const ForceElement& el = *model.force_elements()[e];
  ElementInput in;
  in.time = state.time;
  in.travel = model.travel();
  in.irregularity_scale = ws.irregularity_scale;
  in.internal_states = state.s.data() + model.element_state_offset(index);
  // An element's markers are read in place when they are consecutive; otherwise gathered.
  const int first = model.element_consecutive_markers(index);
  if (first >= 0) {
    in.markers = &ws.marker_kinematics[static_cast<size_t>(first)];
  } else {
    in = GatherElementInput(model, index, state, ws);
  }
  ElementOutput out;
  out.wrenches = &ws.element_wrenches[static_cast<size_t>(model.element_wrench_offset(index))];
  out.stiffness = &ws.element_stiffness[static_cast<size_t>(model.element_wrench_offset(index))];
  out.outputs = ws.element_outputs.data() + model.element_output_offset(index);
  out.internal_state_derivatives = ws.internal_state_derivatives.data() + model.element_state_offset(index);
  el.CalcForces(in, out);
}

}  // namespace

void CalcMarkerKinematics(const Model& model, MarkerIndex marker, const State& state, Workspace& ws) {
  CalcOneMarker(model, static_cast<size_t>(marker.value()), state, ws);
}

void CalcForceElement(const Model& model, ForceElementIndex element, const State& state, Workspace& ws) {
  const ForceElementIndex index = element;
  const int slot0 = model.element_wrench_offset(index);
  for (size_t k = 0; k < model.force_element(index).markers().size(); ++k) {
    ws.element_wrenches[static_cast<size_t>(slot0) + k].setZero();
    ws.element_stiffness[static_cast<size_t>(slot0) + k] = MarkerStiffness();
  }
  CalcOneElement(model, static_cast<size_t>(element.value()), state, ws);
}

void CalcForceElements(const Model& model, const State& state, Workspace& ws, EvaluationScope scope) {
  if (scope == EvaluationScope::kAll) {
    for (Vector6& w : ws.element_wrenches) w.setZero();
    for (MarkerStiffness& k : ws.element_stiffness) k = MarkerStiffness();
    for (size_t e = 0; e < model.force_elements().size(); ++e) CalcOneElement(model, e, state, ws);
    return;
  }
  const AssembledLinearForces& lf = model.linear_forces();
  for (int slot : lf.dynamic_slots) {
    ws.element_wrenches[static_cast<size_t>(slot)].setZero();
    ws.element_stiffness[static_cast<size_t>(slot)] = MarkerStiffness();
  }
  for (int e : lf.dynamic_elements) CalcOneElement(model, static_cast<size_t>(e), state, ws);
}

void CalcBodyForces(const Model& model, const State& state, Workspace& ws) {
  ws.f_bodies.setZero();
  for (const ModalCoordinates& mc : model.modal_coordinates()) {
    const int n = static_cast<int>(mc.stiffness.size());
    ws.f_bodies.segment(mc.offset, n) =
        -mc.stiffness.cwiseProduct(state.q.segment(mc.offset, n)) -
        mc.damping.cwiseProduct(state.v.segment(mc.offset, n));
  }
  const auto& structures = model.structures();
  for (size_t s = 0; s < structures.size(); ++s) {
    const int off = model.structure_offset(StructureIndex(static_cast<int>(s)));
    const int n = structures[s].num_dofs();
    const Structure& st = structures[s];
    if (!st.stiffness_band().empty()) {
      SymmetricBand::MultiplyAdd(st.stiffness_band(), state.q.data() + off, &st.damping_band(),
                                 state.v.data() + off, ws.f_bodies.data() + off, -1.0);
      continue;
    }
    auto f = ws.f_bodies.segment(off, n);
    f.noalias() -= st.stiffness() * state.q.segment(off, n);
    f.noalias() -= st.damping() * state.v.segment(off, n);
  }
}

void CalcGeneralizedForces(const Model& model, const State& state, Workspace& ws) {
  const AssembledLinearForces& lf = model.linear_forces();
  {  // f = p - K q - C v, K and C on one pattern: one pass over the rows
    const AssembledLinearForces::RowSparse& k = lf.evaluation_stiffness;
    const int* outer = k.outerIndexPtr();
    const int* inner = k.innerIndexPtr();
    const double* kv = k.valuePtr();
    const double* cv = lf.evaluation_damping.valuePtr();
    const double* q = state.q.data();
    const double* v = state.v.data();
    const double* p = lf.preload.data();
    double* f = ws.f_elements.data();
    for (int i = 0; i < k.outerSize(); ++i) {
      double s = p[i];
      for (int e = outer[i]; e < outer[i + 1]; ++e) s -= kv[e] * q[inner[e]] + cv[e] * v[inner[e]];
      f[i] = s;
    }
  }
  for (const AssembledLinearForces::Coupling& cp : lf.couplings) {
    const int m = static_cast<int>(cp.stiffness.size());
    auto u = ws.coupling_scratch.head(m);             // g_a q_b
    auto ud = ws.coupling_scratch.segment(m, m);      // g_a v_b
    auto w = ws.coupling_scratch.segment(2 * m, m);   // k_a o_a q + c_a o_a v
    u.noalias() = cp.rows * state.q.segment(cp.offset, cp.size);
    ud.noalias() = cp.rows * state.v.segment(cp.offset, cp.size);
    double* f = ws.f_elements.data();
    for (int a = 0; a < m; ++a) {
      double oq = 0.0, ov = 0.0;
      for (int e = cp.other_start[static_cast<size_t>(a)]; e < cp.other_start[static_cast<size_t>(a) + 1]; ++e) {
        oq += cp.other_value[static_cast<size_t>(e)] * state.q[cp.other_index[static_cast<size_t>(e)]];
        ov += cp.other_value[static_cast<size_t>(e)] * state.v[cp.other_index[static_cast<size_t>(e)]];
      }
      w[a] = cp.stiffness[a] * oq + cp.damping[a] * ov;
      const double back = cp.stiffness[a] * u[a] + cp.damping[a] * ud[a];
      for (int e = cp.other_start[static_cast<size_t>(a)]; e < cp.other_start[static_cast<size_t>(a) + 1]; ++e)
        f[cp.other_index[static_cast<size_t>(e)]] += cp.other_value[static_cast<size_t>(e)] * back;
    }
    ws.f_elements.segment(cp.offset, cp.size).noalias() += cp.rows.transpose() * w;
  }
  for (const AssembledLinearForces::BodyBlock& b : lf.body_blocks) {
    const int n = static_cast<int>(b.stiffness.rows());
    auto f = ws.f_elements.segment(b.offset, n);
    f.noalias() -= b.stiffness * state.q.segment(b.offset, n);
    f.noalias() -= b.damping * state.v.segment(b.offset, n);
  }
  const auto& markers = model.markers();
  const auto& slot_markers = model.slot_markers();
  const double* pool = model.jacobian_data();
  double* f = ws.f_elements.data();
  for (int slot : lf.dynamic_slots) {
    const Marker& mk = markers[static_cast<size_t>(slot_markers[static_cast<size_t>(slot)])];
    const Vector6& w = ws.element_wrenches[static_cast<size_t>(slot)];
    if (mk.moving >= 0) {
      const size_t k = static_cast<size_t>(mk.moving);
      const Eigen::Matrix<double, kLineMaxColumns, 1> g = ws.moving_jacobians[k].transpose() * w;
      ws.f_elements.segment(ws.moving_first[k], ws.moving_columns[k]) += g.head(ws.moving_columns[k]);
      continue;
    }
    const double* j = pool + mk.jacobian_offset;
    for (int c = 0; c < mk.num_dofs; ++c) f[mk.dof_offset + c] += Eigen::Map<const Vector6>(j + 6 * c).dot(w);
  }
  CalcBodyForces(model, state, ws);
  ws.f_total = model.gravity_force() + ws.f_elements + ws.f_bodies;
  if (model.travel_varies()) ws.f_total += model.travel()->Acceleration(state.time) * model.frame_inertia_force();
}

void CalcAccelerations(const Model& model, Workspace& ws) {
  const auto& blocks = model.mass_blocks();
  const bool skip = !ws.skip_mass_blocks.empty();
  for (size_t b = 0; b < blocks.size(); ++b) {
    if (skip && ws.skip_mass_blocks[b]) continue;
    const MassBlock& blk = blocks[b];
    if (blk.diagonal) {
      ws.accelerations.segment(blk.offset, blk.size) =
          model.InverseMassDiagonal(static_cast<int>(b)).cwiseProduct(ws.f_total.segment(blk.offset, blk.size));
    } else if (blk.consistent >= 0) {
      ws.accelerations.segment(blk.offset, blk.size) = ws.f_total.segment(blk.offset, blk.size);
      model.structure(StructureIndex(blk.consistent)).SolveMassInPlace(ws.accelerations.data() + blk.offset);
    } else if (blk.size == 1) {
      ws.accelerations[blk.offset] = model.InverseMassBlock(static_cast<int>(b))(0, 0) * ws.f_total[blk.offset];
    } else {
      ws.accelerations.segment(blk.offset, blk.size).noalias() =
          model.InverseMassBlock(static_cast<int>(b)) * ws.f_total.segment(blk.offset, blk.size);
    }
  }
}

namespace {

void CalcKinematicsInScope(const Model& model, const State& state, Workspace& ws, EvaluationScope scope) {
  if (scope == EvaluationScope::kAll) {
    CalcMarkerKinematics(model, state, ws);
  } else {
    for (int i : model.linear_forces().dynamic_markers) CalcOneMarker(model, static_cast<size_t>(i), state, ws);
  }
}

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

void Evaluate(const Model& model, const State& state, Workspace& ws, EvaluationScope scope) {
  if (!ws.timing) {
    CalcKinematicsInScope(model, state, ws, scope);
    CalcForceElements(model, state, ws, scope);
    CalcGeneralizedForces(model, state, ws);
    CalcAccelerations(model, ws);
    return;
  }
  StageTimes& t = *ws.timing;
  const double t0 = Now();
  CalcKinematicsInScope(model, state, ws, scope);
  const double t1 = Now();
  CalcForceElements(model, state, ws, scope);
  const double t2 = Now();
  CalcGeneralizedForces(model, state, ws);
  const double t3 = Now();
  CalcAccelerations(model, ws);
  const double t4 = Now();
  t.kinematics += t1 - t0;
  t.elements += t2 - t1;
  t.generalized_forces += t3 - t2;
  t.accelerations += t4 - t3;
  ++t.evaluations;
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
  for (size_t s = 0; s < model.structures().size(); ++s) {
    const Structure& st = model.structures()[s];
    const int off = model.structure_offset(StructureIndex(static_cast<int>(s)));
    if (st.lumped()) {
      const auto v = state.v.segment(off, st.num_dofs());
      t += 0.5 * v.dot(st.mass().cwiseProduct(v));
    } else {
      VectorX mv = VectorX::Zero(st.num_dofs());
      st.MultiplyMassAdd(state.v.data() + off, mv.data(), 1.0);
      t += 0.5 * state.v.segment(off, st.num_dofs()).dot(mv);
    }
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
  for (size_t s = 0; s < model.structures().size(); ++s) {
    const Structure& st = model.structures()[s];
    const auto q = state.q.segment(model.structure_offset(StructureIndex(static_cast<int>(s))), st.num_dofs());
    v += 0.5 * q.dot(st.stiffness() * q);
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
  for (size_t s = 0; s < model.structures().size(); ++s) {
    const Structure& st = model.structures()[s];
    const auto v = state.v.segment(model.structure_offset(StructureIndex(static_cast<int>(s))), st.num_dofs());
    p -= v.dot(st.damping() * v);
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
  if (mk.moving >= 0) {  // the structure's acceleration at the moving point (convective terms omitted)
    const size_t k = static_cast<size_t>(mk.moving);
    Eigen::Matrix<double, kLineMaxColumns, 1> a = Eigen::Matrix<double, kLineMaxColumns, 1>::Zero();
    a.head(ws.moving_columns[k]) = ws.accelerations.segment(ws.moving_first[k], ws.moving_columns[k]);
    return ws.moving_jacobians[k] * a;
  }
  return model.MarkerJacobian(marker) * ws.accelerations.segment(mk.dof_offset, mk.num_dofs);
}

}  // namespace raildyn
