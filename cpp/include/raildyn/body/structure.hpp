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

/// A beam line along x inside a structure: nodes at positions x[i] with deflection w at
/// coordinate first + stride i and section rotation psi (= dw/dx) at first + stride i + 1, joined by
/// two-node Timoshenko elements with the interdependent interpolation of Friedman and Kosmatka
/// (Comput. Struct. 47, 1993), shear parameter phi = 12 EI / (kappa G A l^2) per element:
///   w(xi)   = Nw(xi) (w1, psi1, w2, psi2),    xi = (x - x_e) / l
///   psi(xi) = Npsi(xi) (w1, psi1, w2, psi2)
/// It lets a marker move along the structure (a moving load, later a wheel's contact point).
struct BeamLine {
  VectorX x;           // node positions, strictly increasing [m]
  VectorX phi;         // per element (x.size() - 1)
  int first = 0;       // coordinate of w at node 0
  int stride = 2;      // coordinates per node (2: w, psi; the only layout so far)
};

/// Where a moving point is on a beam line: its element's first coordinate and the 6 x 4 Jacobian
/// of the point's motion (z = w, pitch = -psi) on (w1, psi1, w2, psi2), and its x-derivative.
struct LinePoint {
  int first = 0;
  Eigen::Matrix<double, 6, 4> jacobian = Eigen::Matrix<double, 6, 4>::Zero();
  Eigen::Matrix<double, 6, 4> slope = Eigen::Matrix<double, 6, 4>::Zero();  // d jacobian / dx
};

class Structure {
 public:
  using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

  /// Throws ModelError naming the structure, the field and the value: sizes, a non-positive
  /// mass, non-finite or non-symmetric matrices, node coordinates out of range.
  Structure(std::string name, std::vector<std::string> coordinate_names, VectorX mass, Sparse stiffness,
            Sparse damping, std::vector<StructureNode> nodes, BeamLine line = {});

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
  bool has_line() const { return line_.x.size() >= 2; }
  const BeamLine& line() const { return line_; }
  /// The point at x on the beam line; false if x is outside it.
  bool LocateOnLine(double x, LinePoint& point) const;

 private:
  std::string name_;
  std::vector<std::string> coordinate_names_;
  VectorX mass_;
  Sparse stiffness_, damping_;
  std::vector<StructureNode> nodes_;
  BeamLine line_;
};

}  // namespace raildyn
