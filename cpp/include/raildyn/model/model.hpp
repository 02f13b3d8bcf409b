#pragma once
/// @file
/// The immutable model: bodies, markers and force elements, with the state offsets computed by
/// ModelBuilder::Finalize(). Algorithms (evaluation, integrators, linearisation) are free
/// functions or small classes that take a const Model, a State and a Workspace.
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/SparseCore>

#include "raildyn/body/body.hpp"
#include "raildyn/body/structure.hpp"
#include "raildyn/force/force_element.hpp"
#include "raildyn/model/handles.hpp"
#include "raildyn/model/state.hpp"
#include "raildyn/model/travel.hpp"
#include "raildyn/model/workspace.hpp"

namespace raildyn {

/// A point the force elements act on: fixed to a body (at an offset from its centre of gravity,
/// or at a modal interface node), to a node of a structure, or to the ground (the
/// track-following reference frame).
struct Marker {
  std::string name;
  BodyIndex body;        // invalid for a ground or structure marker
  int node = -1;         // interface node of a modal body, or -1
  StructureIndex structure;  // valid for a structure-node or moving marker
  int structure_node = -1;
  int moving = -1;           // index into Model::moving_markers(), or -1
  Vector3 offset = Vector3::Zero();  // from the centre of gravity (body markers) [m]
  Vector3 position = Vector3::Zero(); // reference position in the track frame [m]
  // Set by Finalize():
  int dof_offset = 0;      // first coordinate the marker moves with (its body's, or its node's)
  int num_dofs = 0;        // coordinates it moves with (0 for ground)
  int jacobian_offset = 0; // into Model's Jacobian pool: 6 x num_dofs, column-major
};

/// A marker that travels along a structure's beam line with the model's travel, x(t) = x0 + s(t)
/// (a moving load, a wheel's rail point). Its Jacobian changes with time and lives in the
/// Workspace; its velocity is the total rate of the displacement at the moving point,
///   u' = J(x) q' + V(t) (dJ/dx) q.
struct MovingMarker {
  MarkerIndex marker;
  StructureIndex structure;
  double x0 = 0.0;  // [m]
};

/// A contiguous block of the block-diagonal mass matrix (one body or structure).
struct MassBlock {
  int offset = 0;
  int size = 0;
  int inverse_offset = 0;  // into Model's inverse-mass pool: size x size column-major, or size
  bool diagonal = false;   // a lumped structure: the pool holds the inverse diagonal
  int consistent = -1;     // a structure with a consistent mass: its index (solved by its band; no pool entry)
};

/// The elastic coordinates of one modal body: eta'' = -omega^2 eta - 2 zeta omega eta' + ...
struct ModalCoordinates {
  BodyIndex body;
  int offset = 0;     // first modal coordinate in q
  VectorX stiffness;  // omega_k^2 [1/s^2]
  VectorX damping;    // 2 zeta_k omega_k [1/s]
};

/// The linear spring-dampers (SpringDamper) and constant forces (ConstantForce) whose markers all
/// have constant Jacobians (bodies, modal nodes, structure nodes, ground; not moving markers),
/// assembled by Finalize() into
///   f_linear = p - K q - C v,   K = sum_e D_e^T diag(k_e) D_e,  C alike,
///   p = sum_e D_e^T p_e + sum_f J_f^T w_f,
/// with D_e = J_j - J_i the element's relative-motion Jacobian (exact: the element is linear) and
/// w_f a constant force's wrench on its marker's Jacobian J_f.
/// Stage 3 adds f_linear as two sparse products instead of element-by-element kinematics,
/// wrenches and J^T w (a slab's 100 interface markers with 50 columns each, the track's
/// fasteners and CA mortar). The elements stay in the model: their outputs, energies and
/// Jacobians come from the elements themselves (EvaluationScope::kAll, sensors, linearisation).
/// The couplings within one body (a slab's fasteners and mortar on its 50 coordinates) are dense
/// blocks, multiplied as such; the rest (between bodies, structures and ground) is sparse.
/// A coupling of a body of many coordinates (a modal slab: kCouplingMinDofs or more) with another
/// marker (a fastener between a slab seat and a rail node) would fill K's sparse rows with one
/// entry per body coordinate; stage 3 takes it instead as a Coupling of that body: per element
/// axis a with k_a or c_a, the body's Jacobian row g_a (dense) and the other marker's row o_a
/// (its non-zero entries), and adds
///   f_body += sum_a g_a^T (k_a o_a q + c_a o_a v),   f_other += sum_a o_a^T (k_a g_a q_b + c_a g_a v_b)
/// (the cross terms of -K q - C v: D^T K D has +g^T k o off the diagonal), three dense products
/// per body (a 20 x 50 block per slab) instead of 2 000 sparse entries.
struct AssembledLinearForces {
  using RowSparse = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
  struct BodyBlock {
    int offset = 0;      // the body's first coordinate
    MatrixX stiffness;   // its K block, num_dofs x num_dofs
    MatrixX damping;     // its C block
  };
  struct Coupling {
    int offset = 0, size = 0;    // the body's coordinates
    MatrixX rows;                // m x size: g_a per coupled axis
    VectorX stiffness, damping;  // k_a, c_a (m)
    std::vector<int> other_start;     // m + 1: row a's entries in other_index/other_value
    std::vector<int> other_index;     // coordinates of the other markers
    std::vector<double> other_value;  // their Jacobian entries
  };
  static constexpr int kCouplingMinDofs = 12;
  RowSparse stiffness;                 // K without the body blocks, n x n [N/m, ...]
  RowSparse damping;                   // C without the body blocks, n x n
  RowSparse evaluation_stiffness;      // K without the body blocks and the couplings (stage 3)
  RowSparse evaluation_damping;        // C alike, on K's pattern (compressed; entries one lacks are 0)
  std::vector<Coupling> couplings;     // per body with many coordinates coupled to other markers
  std::vector<BodyBlock> body_blocks;  // per body with a linear element on it (body order)
  VectorX preload;                     // p, n
  std::vector<char> assembled;         // per force element: 1 if it is in K, C, p (a constant force: p only)
  std::vector<int> dynamic_elements;   // the elements evaluated one by one (not assembled), in order
  std::vector<int> dynamic_slots;      // their wrench slots
  std::vector<int> dynamic_markers;    // the markers they read (stage 1 of EvaluationScope::kDynamics)
};

/// The constant part of the system Jacobian (jacobian.hpp), assembled once by Finalize():
///   K0 = K_linear + blocks + diag(omega^2) + sum_s K_s,   C0 alike,
/// from the assembled linear spring-dampers (AssembledLinearForces: the sparse K, C and the
/// dense body blocks), the modal bodies' diagonal stiffness and damping, and the structures'
/// matrices at their offsets. CalcSystemJacobian adds the dynamic elements' terms to it.
struct ConstantJacobian {
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> stiffness;  // K0, n x n
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> damping;    // C0, n x n
};

class Model {
 public:
  /// Per modal body, its elastic coordinates' offset, stiffness and damping.
  const std::vector<ModalCoordinates>& modal_coordinates() const { return modal_coordinates_; }
  int num_coordinates() const { return num_coordinates_; }
  int num_internal_states() const { return num_internal_states_; }
  double gravity() const { return gravity_; }

  const std::vector<Body>& bodies() const { return bodies_; }
  const std::vector<Marker>& markers() const { return markers_; }
  const std::vector<std::shared_ptr<const ForceElement>>& force_elements() const {
    return elements_;
  }
  const Body& body(BodyIndex index) const { return bodies_.at(index.value()); }
  const std::vector<Structure>& structures() const { return structures_; }
  const std::vector<MovingMarker>& moving_markers() const { return moving_markers_; }
  const Structure& structure(StructureIndex index) const { return structures_.at(index.value()); }
  StructureIndex FindStructure(const std::string& name) const;
  /// Offset of a structure's first coordinate in q and v (structures follow the bodies).
  int structure_offset(StructureIndex index) const { return structure_offsets_.at(index.value()); }
  const Marker& marker(MarkerIndex index) const { return markers_.at(index.value()); }
  const ForceElement& force_element(ForceElementIndex index) const {
    return *elements_.at(index.value());
  }

  BodyIndex FindBody(const std::string& name) const;
  MarkerIndex FindMarker(const std::string& name) const;
  ForceElementIndex FindForceElement(const std::string& name) const;

  /// Offset of a body's first coordinate in q and v.
  int body_offset(BodyIndex index) const { return body_offsets_.at(index.value()); }
  /// Offset of an element's first internal state in s, its first output and first wrench slot.
  int element_state_offset(ForceElementIndex i) const { return element_state_offsets_.at(i.value()); }
  int element_output_offset(ForceElementIndex i) const { return element_output_offsets_.at(i.value()); }
  int element_wrench_offset(ForceElementIndex i) const { return element_wrench_offsets_.at(i.value()); }
  int num_wrench_slots() const { return num_wrench_slots_; }
  /// Marker of each wrench slot (attachment of an element to a marker), slot order.
  const std::vector<int>& slot_markers() const { return slot_markers_; }
  /// First marker of an element whose markers are consecutive (read in place), or -1.
  int element_consecutive_markers(ForceElementIndex i) const { return element_consecutive_markers_[i.value()]; }
  /// Raw Jacobian pool: marker m's 6 x num_dofs block starts at markers()[m].jacobian_offset.
  const double* jacobian_data() const { return jacobian_pool_.data(); }
  /// The assembled linear spring-dampers (see AssembledLinearForces).
  const AssembledLinearForces& linear_forces() const { return linear_forces_; }
  /// The constant part of K and C (see ConstantJacobian).
  const ConstantJacobian& constant_jacobian() const { return constant_jacobian_; }
  int num_element_outputs() const { return num_element_outputs_; }

  /// "carbody.z", "carbody.mode[0]", ... one per coordinate; "yaw_damper.s" per internal state.
  const std::vector<std::string>& coordinate_names() const { return coordinate_names_; }
  const std::vector<std::string>& internal_state_names() const { return internal_state_names_; }
  /// Index of a coordinate by its full name ("body.dof"); throws ModelError listing the choices.
  int FindCoordinate(const std::string& name) const;
  int FindInternalState(const std::string& name) const;
  /// The component (body or element) that owns coordinate i / internal state i.
  const std::string& coordinate_owner(int i) const { return coordinate_owner_.at(i); }
  const std::string& internal_state_owner(int i) const { return internal_state_owner_.at(i); }

  /// 6 x num_dofs Jacobian of a marker (motion of the marker per body coordinate).
  Eigen::Map<const MatrixX> MarkerJacobian(MarkerIndex index) const;
  const std::vector<MassBlock>& mass_blocks() const { return mass_blocks_; }
  /// Inverse of a dense block (size x size). Not for diagonal blocks (see InverseMassDiagonal)
  /// nor for a consistent structure's (Structure::SolveMassInPlace).
  Eigen::Map<const MatrixX> InverseMassBlock(int block) const;
  Eigen::Map<const VectorX> InverseMassDiagonal(int block) const;
  /// The full mass matrix (dense; for linearisation and tests).
  MatrixX MassMatrix() const;
  /// Generalised gravity force (constant in the small-displacement formulation).
  const VectorX& gravity_force() const { return gravity_force_; }
  /// The model's one travel (travel.hpp): a constant speed (0 when nothing moves) or a speed
  /// profile, read by every moving marker and wheel-rail contact. Never null.
  const TravelProfile* travel() const { return &travel_; }
  /// True for a speed profile (the travelling frame then accelerates).
  bool travel_varies() const { return !travel_.constant(); }
  /// Distance travelled [m] and speed [m/s] at time t.
  double TravelledDistance(double t) const { return travel_.Distance(t); }
  double TravelSpeed(double t) const { return travel_.Speed(t); }
  /// Generalised force per unit frame acceleration on the bodies in the travelling frame
  /// (-m on x, +I_yy / r on a rolling body's pitch); f += a(t) * this.
  const VectorX& frame_inertia_force() const { return frame_inertia_force_; }

  State MakeState() const;
  Workspace MakeWorkspace() const;

  /// Throws DivergenceError naming the first component with a non-finite coordinate, velocity or
  /// internal state, or a coordinate or velocity of magnitude >= `limit` (a runaway; in m, rad,
  /// m/s or rad/s; internal states are only checked for finiteness), with its values. One
  /// vectorised pass over q and v: cheap enough for every step.
  void CheckFinite(const State& state, double limit = std::numeric_limits<double>::infinity()) const;

 private:
  friend class ModelBuilder;
  Model() = default;

  double gravity_ = 9.81;
  std::vector<Body> bodies_;
  std::vector<Structure> structures_;
  std::vector<int> structure_offsets_;
  std::unordered_map<std::string, int> structure_by_name_;
  std::vector<Marker> markers_;
  std::vector<MovingMarker> moving_markers_;
  std::vector<std::shared_ptr<const ForceElement>> elements_;
  std::unordered_map<std::string, int> body_by_name_, marker_by_name_, element_by_name_;
  std::unordered_map<std::string, int> coordinate_by_name_, internal_state_by_name_;

  int num_coordinates_ = 0;
  int num_internal_states_ = 0;
  int num_wrench_slots_ = 0;
  int num_element_outputs_ = 0;
  std::vector<int> body_offsets_;
  std::vector<int> element_state_offsets_, element_output_offsets_, element_wrench_offsets_;
  std::vector<int> slot_markers_, element_consecutive_markers_;
  std::vector<std::string> coordinate_names_, internal_state_names_;
  std::vector<std::string> coordinate_owner_, internal_state_owner_;
  std::vector<double> jacobian_pool_;
  std::vector<MassBlock> mass_blocks_;
  std::vector<double> inverse_mass_pool_;
  VectorX gravity_force_;
  TravelProfile travel_{0.0};
  VectorX frame_inertia_force_;
  std::vector<ModalCoordinates> modal_coordinates_;
  AssembledLinearForces linear_forces_;
  ConstantJacobian constant_jacobian_;
};

}  // namespace raildyn
