#pragma once
/// @file
/// One evaluation of the model at (t, q, v, s), as named stages run in order. Each stage writes
/// its own arrays of the Workspace:
///   1. CalcMarkerKinematics   marker displacement and velocity, u_P = J_P q_B, u'_P = J_P v_B
///   2. CalcForceElements      wrenches per attachment, element outputs, ds/dt
///   3. CalcGeneralizedForces  f_elements = sum J_P^T w_P, f_bodies (modal), f_total (+ gravity)
///   4. CalcAccelerations      a = M^-1 f_total (block-diagonal M)
#include "raildyn/model/model.hpp"

namespace raildyn {

void CalcMarkerKinematics(const Model& model, const State& state, Workspace& ws);
void CalcForceElements(const Model& model, const State& state, Workspace& ws);
void CalcBodyForces(const Model& model, const State& state, Workspace& ws);
void CalcGeneralizedForces(const Model& model, const State& state, Workspace& ws);
void CalcAccelerations(const Model& model, Workspace& ws);

/// Runs all four stages.
void Evaluate(const Model& model, const State& state, Workspace& ws);

/// Throws DivergenceError naming the first body (and the force element, if one produced a
/// non-finite wrench) whose acceleration or internal-state derivative is non-finite after
/// Evaluate(). Cheap when all is finite.
void CheckFiniteEvaluation(const Model& model, const State& state, const Workspace& ws);

/// Gathers one element's input (time, local copy of its markers' kinematics, its states) from
/// the workspace after stage 1.
ElementInput GatherElementInput(const Model& model, ForceElementIndex e, const State& state,
                                Workspace& ws);

/// Energies at a state (runs stage 1 itself).
double CalcKineticEnergy(const Model& model, const State& state);
double CalcPotentialEnergy(const Model& model, const State& state, Workspace& ws);
/// Power of the non-conservative forces (dissipation, external loads, modal damping).
double CalcNonConservativePower(const Model& model, const State& state, Workspace& ws);

/// Motion of a marker from the accelerations of stage 4: J_P a_B.
Vector6 MarkerAcceleration(const Model& model, MarkerIndex marker, const Workspace& ws);

}  // namespace raildyn
