#pragma once
/// @file
/// A linear structure discretised by finite elements (a rail, later a slab): many coordinates
/// with constant matrices,
///   M q'' + C q' + K q = f,   M diagonal (lumped) [kg, kg m^2], K, C sparse, symmetric
/// assembled by the caller (raildyn.track builds Timoshenko rail elements). Nodes map the six
/// motion components (x, y, z, roll, pitch, yaw) of a point to coordinates of the structure,
/// with a sign (a rail's section rotation psi = dw/dx is a pitch of -psi), so markers, sensors and
/// force elements attach to a structure exactly as to a body.
#include <array>
#include <string>
#include <vector>

#include <Eigen/SparseCore>

#include "raildyn/model/types.hpp"

namespace raildyn {

struct StructureNode {
  std::string name;
  Vector3 position = Vector3::Zero();
  std::array<int, 6> coordinates{{-1, -1, -1, -1, -1, -1}};  // local coordinate per motion, or -1
  std::array<double, 6> signs{{1, 1, 1, 1, 1, 1}};
};

class Structure {
 public:
  using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

  /// Throws ModelError naming the structure, the field and the value: sizes, a non-positive
  /// mass, non-finite or non-symmetric matrices, node coordinates out of range.
  Structure(std::string name, std::vector<std::string> coordinate_names, VectorX mass, Sparse stiffness,
            Sparse damping, std::vector<StructureNode> nodes);

  const std::string& name() const { return name_; }
  int num_dofs() const { return static_cast<int>(mass_.size()); }
  const std::vector<std::string>& coordinate_names() const { return coordinate_names_; }
  const VectorX& mass() const { return mass_; }
  const Sparse& stiffness() const { return stiffness_; }
  const Sparse& damping() const { return damping_; }
  const std::vector<StructureNode>& nodes() const { return nodes_; }
  int FindNode(const std::string& node) const;  // throws ModelError if unknown
  /// First local coordinate and count of the contiguous range a node's motions use.
  std::pair<int, int> NodeRange(int node) const;
  /// 6 x range Jacobian of a node (motion per coordinate of NodeRange).
  MatrixX NodeJacobian(int node) const;
  /// Generalised gravity force: m g on every coordinate that is a node's z translation.
  VectorX GravityForce(double g) const;

 private:
  std::string name_;
  std::vector<std::string> coordinate_names_;
  VectorX mass_;
  Sparse stiffness_, damping_;
  std::vector<StructureNode> nodes_;
};

}  // namespace raildyn
