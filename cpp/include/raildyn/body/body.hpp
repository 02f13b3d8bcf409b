#pragma once
/// @file
/// A body of the vehicle model: rigid motion in a subset of its six rigid degrees of freedom
/// (x, y, z, roll, pitch, yaw) plus, for a modal (flexible) body, n elastic modal coordinates.
///
/// Mass matrix (constant, small-displacement formulation about the centre of gravity):
///   M_B = blockdiag(m I3, I_G, I_n)  restricted to the active rigid dofs,
/// with I_G the 3x3 inertia tensor about the centre of gravity [kg m^2] and mass-normalised
/// free-free modes (mean-axis frame: rigid and elastic coordinates are inertially uncoupled).
/// Modal coordinate eta_k carries the internal force  -omega_k^2 eta_k - 2 zeta_k omega_k eta_k'.
#include <array>
#include <string>
#include <vector>

#include "raildyn/model/types.hpp"

namespace raildyn {

/// An interface node of a modal body: its position relative to the centre of gravity [m] and the
/// values of the mass-normalised mode shapes there, 6 x n (translations [m/sqrt(kg)] and
/// rotations [rad/sqrt(kg)] per unit modal coordinate).
struct InterfaceNode {
  std::string name;
  Vector3 position = Vector3::Zero();
  MatrixX shapes;  // 6 x n_modes
};

/// Elastic modes of a modal body.
struct ModalData {
  std::vector<std::string> mode_names;  // n; e.g. "first vertical bending"
  VectorX frequencies;                  // n, natural frequencies [Hz], > 0
  VectorX damping_ratios;               // n, modal damping ratios [-], >= 0
  std::vector<InterfaceNode> nodes;
};

class Body {
 public:
  static constexpr int kNumRigidDofs = 6;
  static const std::array<const char*, 6>& RigidDofNames();

  /// `dofs` lists the active rigid dofs by name ("x", "y", "z", "roll", "pitch", "yaw"), or "all".
  /// Throws ModelError on a non-positive mass, an inertia that is not symmetric positive definite
  /// (where rotations are active), an unknown dof name or bad modal data.
  Body(std::string name, double mass, const Matrix3& inertia, const std::vector<std::string>& dofs,
       const Vector3& position, ModalData modal = {});

  const std::string& name() const { return name_; }
  double mass() const { return mass_; }
  const Matrix3& inertia() const { return inertia_; }
  /// Reference position of the centre of gravity in the track frame [m].
  const Vector3& position() const { return position_; }
  /// Indices (0..5) of the active rigid dofs, in state order.
  const std::vector<int>& rigid_dofs() const { return rigid_dofs_; }
  int num_modes() const { return static_cast<int>(modal_.frequencies.size()); }
  int num_dofs() const { return static_cast<int>(rigid_dofs_.size()) + num_modes(); }
  bool is_modal() const { return num_modes() > 0; }
  const ModalData& modal() const { return modal_; }

  /// Names of the coordinates, e.g. {"z", "pitch", "mode[0]"} (mode names where given).
  std::vector<std::string> CoordinateNames() const;
  /// ndof x ndof mass matrix.
  MatrixX MassMatrix() const;
  /// 6 x ndof Jacobian of a point rigidly attached at `offset` from the centre of gravity:
  /// u_P = dx + dtheta x offset, theta_P = dtheta.
  MatrixX PointJacobian(const Vector3& offset) const;
  /// 6 x ndof Jacobian of an interface node: the rigid part at the node position plus its shapes.
  MatrixX NodeJacobian(int node) const;
  int FindNode(const std::string& node_name) const;  // throws ModelError if unknown
  /// Generalised gravity force for acceleration g along +z (downward) [N, N m].
  VectorX GravityForce(double g) const;

 private:
  std::string name_;
  double mass_;
  Matrix3 inertia_;
  Vector3 position_;
  std::vector<int> rigid_dofs_;
  ModalData modal_;
};

}  // namespace raildyn
