#include "raildyn/body/body.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "raildyn/model/errors.hpp"

namespace raildyn {
namespace {

Matrix3 Skew(const Vector3& r) {
  Matrix3 s;
  s << 0.0, -r.z(), r.y(), r.z(), 0.0, -r.x(), -r.y(), r.x(), 0.0;
  return s;
}

std::string Invalid(const std::string& body, const std::string& field, const std::string& value,
                    const std::string& expected) {
  return InvalidField("body", body, field, value, expected);
}

}  // namespace

const std::array<const char*, 6>& Body::RigidDofNames() {
  static const std::array<const char*, 6> names = {"x", "y", "z", "roll", "pitch", "yaw"};
  return names;
}

Body::Body(std::string name, double mass, const Matrix3& inertia,
           const std::vector<std::string>& dofs, const Vector3& position, ModalData modal)
    : name_(std::move(name)), mass_(mass), inertia_(inertia), position_(position),
      modal_(std::move(modal)) {
  if (name_.empty()) throw ModelError("body: field 'name' is empty: expected a non-empty name");
  if (!(std::isfinite(mass_) && mass_ > 0.0))
    throw ModelError(Invalid(name_, "mass", FormatNumber(mass_), "a finite mass > 0 kg"));
  if (!position_.allFinite())
    throw ModelError(Invalid(name_, "position", "non-finite", "finite coordinates in m"));

  std::array<bool, 6> active{};
  for (const std::string& dof : dofs) {
    if (dof == "all") {
      active.fill(true);
      continue;
    }
    const auto& names = RigidDofNames();
    auto it = std::find(names.begin(), names.end(), dof);
    if (it == names.end())
      throw ModelError(Invalid(name_, "dofs", "'" + dof + "'",
                               "one of x, y, z, roll, pitch, yaw or all"));
    active[static_cast<size_t>(it - names.begin())] = true;
  }
  for (int i = 0; i < 6; ++i)
    if (active[static_cast<size_t>(i)]) rigid_dofs_.push_back(i);

  const bool rotates = std::any_of(rigid_dofs_.begin(), rigid_dofs_.end(), [](int d) { return d >= 3; });
  if (!inertia_.allFinite())
    throw ModelError(Invalid(name_, "inertia", "non-finite", "a finite 3x3 tensor in kg m^2"));
  if (rotates) {
    if ((inertia_ - inertia_.transpose()).norm() > 1e-9 * std::max(1.0, inertia_.norm()))
      throw ModelError(Invalid(name_, "inertia", "non-symmetric tensor", "a symmetric 3x3 tensor"));
    Eigen::SelfAdjointEigenSolver<Matrix3> eig(inertia_);
    const double lowest = eig.eigenvalues().minCoeff();
    if (!(lowest > 0.0))
      throw ModelError(Invalid(name_, "inertia",
                               "tensor with principal moment " + FormatNumber(lowest),
                               "a positive definite tensor (all principal moments > 0 kg m^2)"));
  }

  const int n = num_modes();
  if (modal_.damping_ratios.size() != n)
    throw ModelError(Invalid(name_, "modes.damping_ratios",
                             std::to_string(modal_.damping_ratios.size()) + " values",
                             std::to_string(n) + " values, one per mode"));
  if (!modal_.mode_names.empty() && static_cast<int>(modal_.mode_names.size()) != n)
    throw ModelError(Invalid(name_, "modes.names", std::to_string(modal_.mode_names.size()) + " names",
                             std::to_string(n) + " names, one per mode"));
  for (int k = 0; k < n; ++k) {
    if (!(std::isfinite(modal_.frequencies[k]) && modal_.frequencies[k] > 0.0))
      throw ModelError(Invalid(name_, "modes.frequencies[" + std::to_string(k) + "]",
                               FormatNumber(modal_.frequencies[k]), "a frequency > 0 Hz"));
    if (!(std::isfinite(modal_.damping_ratios[k]) && modal_.damping_ratios[k] >= 0.0))
      throw ModelError(Invalid(name_, "modes.damping_ratios[" + std::to_string(k) + "]",
                               FormatNumber(modal_.damping_ratios[k]), "a damping ratio >= 0"));
  }
  for (size_t i = 0; i < modal_.nodes.size(); ++i) {
    const InterfaceNode& node = modal_.nodes[i];
    const std::string field = "nodes[" + std::to_string(i) + "]";
    if (node.shapes.rows() != 6 || node.shapes.cols() != n)
      throw ModelError(Invalid(name_, field + ".shapes",
                               std::to_string(node.shapes.rows()) + "x" + std::to_string(node.shapes.cols()),
                               "a 6x" + std::to_string(n) + " matrix (translations, rotations per mode)"));
    if (!node.shapes.allFinite() || !node.position.allFinite())
      throw ModelError(Invalid(name_, field, "non-finite values", "finite position and shapes"));
  }
}

std::vector<std::string> Body::CoordinateNames() const {
  std::vector<std::string> names;
  for (int d : rigid_dofs_) names.emplace_back(RigidDofNames()[static_cast<size_t>(d)]);
  for (int k = 0; k < num_modes(); ++k)
    names.push_back(modal_.mode_names.empty() || modal_.mode_names[static_cast<size_t>(k)].empty()
                        ? "mode[" + std::to_string(k) + "]"
                        : modal_.mode_names[static_cast<size_t>(k)]);
  return names;
}

MatrixX Body::MassMatrix() const {
  Matrix6 rigid = Matrix6::Zero();
  rigid.topLeftCorner<3, 3>() = mass_ * Matrix3::Identity();
  rigid.bottomRightCorner<3, 3>() = inertia_;
  const int nr = static_cast<int>(rigid_dofs_.size());
  MatrixX m = MatrixX::Zero(num_dofs(), num_dofs());
  for (int a = 0; a < nr; ++a)
    for (int b = 0; b < nr; ++b) m(a, b) = rigid(rigid_dofs_[a], rigid_dofs_[b]);
  for (int k = 0; k < num_modes(); ++k) m(nr + k, nr + k) = 1.0;  // mass-normalised modes
  return m;
}

MatrixX Body::PointJacobian(const Vector3& offset) const {
  Eigen::Matrix<double, 6, 6> full = Eigen::Matrix<double, 6, 6>::Zero();
  full.topLeftCorner<3, 3>().setIdentity();
  full.topRightCorner<3, 3>() = -Skew(offset);  // dtheta x r = -[r]x dtheta
  full.bottomRightCorner<3, 3>().setIdentity();
  MatrixX j = MatrixX::Zero(6, num_dofs());
  for (size_t a = 0; a < rigid_dofs_.size(); ++a) j.col(static_cast<int>(a)) = full.col(rigid_dofs_[a]);
  return j;
}

MatrixX Body::NodeJacobian(int node) const {
  const InterfaceNode& n = modal_.nodes.at(static_cast<size_t>(node));
  MatrixX j = PointJacobian(n.position);
  j.rightCols(num_modes()) = n.shapes;
  return j;
}

int Body::FindNode(const std::string& node_name) const {
  std::string known;
  for (size_t i = 0; i < modal_.nodes.size(); ++i) {
    if (modal_.nodes[i].name == node_name) return static_cast<int>(i);
    known += (known.empty() ? "" : ", ") + modal_.nodes[i].name;
  }
  throw ModelError(Invalid(name_, "node", "'" + node_name + "'",
                           known.empty() ? "a body with interface nodes (this one has none)"
                                         : "one of: " + known));
}

VectorX Body::GravityForce(double g) const {
  VectorX f = VectorX::Zero(num_dofs());
  for (size_t a = 0; a < rigid_dofs_.size(); ++a)
    if (rigid_dofs_[a] == 2) f[static_cast<int>(a)] = mass_ * g;
  return f;
}

}  // namespace raildyn
