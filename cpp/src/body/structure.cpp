#include "raildyn/body/structure.hpp"

#include <algorithm>
#include <cmath>

#include "raildyn/model/errors.hpp"

namespace raildyn {
namespace {

std::string Invalid(const std::string& s, const std::string& field, const std::string& value,
                    const std::string& expected) {
  return InvalidField("structure", s, field, value, expected);
}

void RequireSymmetricFinite(const std::string& s, const std::string& field, const Structure::Sparse& m, int n) {
  if (m.rows() != n || m.cols() != n)
    throw ModelError(Invalid(s, field, std::to_string(m.rows()) + "x" + std::to_string(m.cols()),
                             "a " + std::to_string(n) + "x" + std::to_string(n) + " matrix"));
  for (int c = 0; c < m.outerSize(); ++c)
    for (Structure::Sparse::InnerIterator it(m, c); it; ++it)
      if (!std::isfinite(it.value()))
        throw ModelError(Invalid(s, field, "non-finite entry at (" + std::to_string(it.row()) + ", " +
                                               std::to_string(it.col()) + ")", "finite values"));
  const double scale = std::max(1.0, m.cwiseAbs().sum() / std::max<double>(1.0, m.nonZeros()));
  if (Structure::Sparse(m - Structure::Sparse(m.transpose())).cwiseAbs().sum() > 1e-9 * scale * std::max<double>(1.0, m.nonZeros()))
    throw ModelError(Invalid(s, field, "a non-symmetric matrix", "a symmetric matrix"));
}

}  // namespace

Structure::Structure(std::string name, std::vector<std::string> coordinate_names, VectorX mass,
                     Sparse stiffness, Sparse damping, std::vector<StructureNode> nodes)
    : name_(std::move(name)), coordinate_names_(std::move(coordinate_names)), mass_(std::move(mass)),
      stiffness_(std::move(stiffness)), damping_(std::move(damping)), nodes_(std::move(nodes)) {
  if (name_.empty()) throw ModelError("structure: field 'name' is empty: expected a non-empty name");
  const int n = num_dofs();
  if (n == 0) throw ModelError(Invalid(name_, "mass", "0 coordinates", "at least one coordinate"));
  if (static_cast<int>(coordinate_names_.size()) != n)
    throw ModelError(Invalid(name_, "coordinate_names", std::to_string(coordinate_names_.size()) + " names",
                             std::to_string(n) + " names, one per coordinate"));
  for (int i = 0; i < n; ++i)
    if (!(std::isfinite(mass_[i]) && mass_[i] > 0.0))
      throw ModelError(Invalid(name_, "mass[" + std::to_string(i) + "]", FormatNumber(mass_[i]),
                               "a finite lumped mass or inertia > 0"));
  RequireSymmetricFinite(name_, "stiffness", stiffness_, n);
  RequireSymmetricFinite(name_, "damping", damping_, n);
  stiffness_.makeCompressed();
  damping_.makeCompressed();
  for (size_t k = 0; k < nodes_.size(); ++k)
    for (int c = 0; c < 6; ++c) {
      const int i = nodes_[k].coordinates[static_cast<size_t>(c)];
      if (i < -1 || i >= n)
        throw ModelError(Invalid(name_, "nodes[" + std::to_string(k) + "].coordinates[" + std::to_string(c) + "]",
                                 std::to_string(i), "-1 or a coordinate index below " + std::to_string(n)));
    }
}

int Structure::FindNode(const std::string& node) const {
  for (size_t i = 0; i < nodes_.size(); ++i)
    if (nodes_[i].name == node) return static_cast<int>(i);
  throw ModelError(Invalid(name_, "node", "'" + node + "'",
                           "a node of the structure (" + std::to_string(nodes_.size()) + " nodes, e.g. '" +
                               (nodes_.empty() ? std::string() : nodes_.front().name) + "')"));
}

std::pair<int, int> Structure::NodeRange(int node) const {
  const StructureNode& nd = nodes_.at(static_cast<size_t>(node));
  int lo = num_dofs(), hi = -1;
  for (int i : nd.coordinates)
    if (i >= 0) {
      lo = std::min(lo, i);
      hi = std::max(hi, i);
    }
  if (hi < 0) return {0, 0};
  return {lo, hi - lo + 1};
}

MatrixX Structure::NodeJacobian(int node) const {
  const StructureNode& nd = nodes_.at(static_cast<size_t>(node));
  const auto [first, count] = NodeRange(node);
  MatrixX j = MatrixX::Zero(6, count);
  for (int c = 0; c < 6; ++c) {
    const int i = nd.coordinates[static_cast<size_t>(c)];
    if (i >= 0) j(c, i - first) = nd.signs[static_cast<size_t>(c)];
  }
  return j;
}

VectorX Structure::GravityForce(double g) const {
  VectorX f = VectorX::Zero(num_dofs());
  for (const StructureNode& nd : nodes_) {
    const int i = nd.coordinates[2];
    if (i >= 0) f[i] = nd.signs[2] * mass_[i] * g;
  }
  return f;
}

}  // namespace raildyn
