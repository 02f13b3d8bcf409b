#include "raildyn/model/model_builder.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "raildyn/force/constant_force.hpp"
#include "raildyn/force/spring_damper.hpp"

#include "raildyn/model/errors.hpp"
#include "raildyn/model/jacobian.hpp"

namespace raildyn {

void ModelBuilder::SetSpeed(double speed) {
  RequireOpen();
  if (travel_)
    throw ModelError(InvalidField("model", "model", "travel", "a second travel (speed " + FormatNumber(speed) + " m/s)",
                                  "one travel per model, already set by " + travel_source_));
  travel_ = TravelProfile(speed);
  travel_source_ = "ModelBuilder::SetSpeed";
}

void ModelBuilder::SetTravel(TravelProfile travel, std::vector<std::pair<BodyIndex, double>> bodies) {
  RequireOpen();
  if (travel_)
    throw ModelError(InvalidField("model", "model", "travel", "a second travel (a speed profile)",
                                  "one travel per model, already set by " + travel_source_));
  for (const auto& [index, radius] : bodies) {
    if (index.value() < 0 || index.value() >= static_cast<int>(bodies_.size()))
      throw ModelError(InvalidField("travel", "speed profile", "bodies", std::to_string(index.value()),
                                    "bodies of this model"));
    if (!(std::isfinite(radius) && radius >= 0.0))
      throw ModelError(InvalidField("travel", bodies_[static_cast<size_t>(index.value())].name(), "rolling radius",
                                    FormatNumber(radius), "a radius >= 0 m (0: not rolling)"));
  }
  travel_ = std::move(travel);
  travel_source_ = "ModelBuilder::SetTravel";
  travelling_bodies_ = std::move(bodies);
}

void ModelBuilder::ResolveTravel() {
  // Every speed given, in the order given: moving markers, then travelling elements.
  std::vector<std::pair<std::string, double>> given = given_speeds_;
  std::vector<std::string> travellers;  // elements that need a travel speed > 0
  for (const auto& e : elements_) {
    if (!e->travels()) continue;
    travellers.push_back(e->kind() + " '" + e->name() + "'");
    if (e->given_speed() > 0.0) given.emplace_back(travellers.back(), e->given_speed());
  }
  std::string source = travel_source_;
  if (!travel_) {
    travel_ = TravelProfile(given.empty() ? 0.0 : given.front().second);
    source = given.empty() ? "no travel (nothing was given a speed)" : given.front().first;
  }
  const double reference = travel_->initial_speed();
  const std::string of_source =
      source + (travel_->constant() ? ", " : "'s first speed, ") + FormatNumber(reference) + " m/s";
  for (const auto& [who, speed] : given)
    if (!(std::abs(speed - reference) <= 1e-12 * std::max(1.0, std::abs(reference))))
      throw ModelError(who + ": field 'speed' = " + FormatNumber(speed) + " m/s disagrees with the model's travel (" +
                       of_source + "): expected one travel per model (the same speed everywhere, or set it once "
                       "with ModelBuilder::SetSpeed / SetTravel and give the elements none)");
  if (!travellers.empty() && !(reference > 0.0))
    throw ModelError(travellers.front() + ": needs the model's travel at a speed > 0 m/s, has " +
                     FormatNumber(reference) + " m/s (" + source + "): expected ModelBuilder::SetSpeed / SetTravel or a "
                     "speed given to the element");
}

ModelBuilder::ModelBuilder(double gravity) : gravity_(gravity) {
  if (!std::isfinite(gravity_))
    throw ModelError(InvalidField("model", "model", "gravity", FormatNumber(gravity_),
                                  "a finite acceleration in m/s^2"));
}

void ModelBuilder::RequireOpen() const {
  if (finalized_)
    throw ModelError("model builder: already finalized; make a new ModelBuilder to build another model");
}

void ModelBuilder::RequireUniqueName(const std::string& kind, const std::string& name) const {
  if (name.empty()) throw ModelError(kind + ": field 'name' is empty: expected a non-empty name");
  auto it = kind_by_name_.find(name);
  if (it != kind_by_name_.end())
    throw ModelError(kind + " '" + name + "': field 'name' is already used by a " + it->second +
                     ": expected a unique name");
}

const Structure& ModelBuilder::RequireStructure(const std::string& marker, StructureIndex structure) const {
  if (!structure.is_valid() || structure.value() >= static_cast<int>(structures_.size()))
    throw ModelError(InvalidField("marker", marker, "structure", std::to_string(structure.value()),
                                  "the index of a structure of this builder"));
  return structures_[static_cast<size_t>(structure.value())];
}

MarkerIndex ModelBuilder::PushMarker(Marker marker) {
  kind_by_name_.emplace(marker.name, "marker");
  markers_.push_back(std::move(marker));
  return MarkerIndex(num_markers() - 1);
}

void ModelBuilder::RequireBody(const std::string& marker, BodyIndex body) const {
  if (!body.is_valid() || body.value() >= num_bodies())
    throw ModelError(InvalidField("marker", marker, "body", std::to_string(body.value()),
                                  "the index of a body of this builder"));
}

BodyIndex ModelBuilder::AddBody(Body body) {
  RequireOpen();
  RequireUniqueName("body", body.name());
  kind_by_name_.emplace(body.name(), "body");
  bodies_.push_back(std::move(body));
  return BodyIndex(static_cast<int>(bodies_.size()) - 1);
}

StructureIndex ModelBuilder::AddStructure(Structure structure) {
  RequireOpen();
  RequireUniqueName("structure", structure.name());
  kind_by_name_.emplace(structure.name(), "structure");
  structures_.push_back(std::move(structure));
  return StructureIndex(static_cast<int>(structures_.size()) - 1);
}

MarkerIndex ModelBuilder::AddStructureNodeMarker(const std::string& name, StructureIndex structure,
                                                 const std::string& node) {
  RequireOpen();
  RequireUniqueName("marker", name);
  const Structure& s = RequireStructure(name, structure);
  Marker m;
  m.name = name;
  m.structure = structure;
  m.structure_node = s.FindNode(node);
  m.position = s.nodes()[static_cast<size_t>(m.structure_node)].position;
  m.offset = m.position;
  return PushMarker(std::move(m));
}

MarkerIndex ModelBuilder::AddMovingMarker(const std::string& name, StructureIndex structure, double x0,
                                          double speed) {
  RequireOpen();
  if (!std::isfinite(speed))
    throw ModelError(InvalidField("marker", name, "speed", FormatNumber(speed), "a finite speed in m/s"));
  const MarkerIndex index = AddMovingMarker(name, structure, x0);
  given_speeds_.emplace_back("moving marker '" + name + "'", speed);
  return index;
}

MarkerIndex ModelBuilder::AddMovingMarker(const std::string& name, StructureIndex structure, double x0) {
  RequireOpen();
  RequireUniqueName("marker", name);
  const Structure& s = RequireStructure(name, structure);
  if (!s.has_line())
    throw ModelError(InvalidField("marker", name, "structure", "'" + s.name() + "'",
                                  "a structure with a beam line (a rail) to move along"));
  if (!std::isfinite(x0))
    throw ModelError(InvalidField("marker", name, "x0", FormatNumber(x0), "a finite position in m"));
  LinePoint probe;
  if (!s.LocateOnLine(x0, probe))
    throw ModelError(InvalidField("marker", name, "x0", FormatNumber(x0) + " m",
                                  "a position on structure '" + s.name() + "' (" + FormatNumber(s.line().x[0]) +
                                      " to " + FormatNumber(s.line().x[s.line().x.size() - 1]) + " m)"));
  Marker m;
  m.name = name;
  m.structure = structure;
  m.moving = static_cast<int>(moving_markers_.size());
  m.position = Vector3(x0, 0.0, 0.0);
  m.offset = m.position;
  moving_markers_.push_back({MarkerIndex(num_markers()), structure, x0});
  return PushMarker(std::move(m));
}

MarkerIndex ModelBuilder::AddMarker(const std::string& name, BodyIndex body, const Vector3& offset) {
  RequireOpen();
  RequireUniqueName("marker", name);
  RequireBody(name, body);
  if (!offset.allFinite())
    throw ModelError(InvalidField("marker", name, "offset", "non-finite", "finite coordinates in m"));
  Marker m;
  m.name = name;
  m.body = body;
  m.offset = offset;
  m.position = bodies_[static_cast<size_t>(body.value())].position() + offset;
  return PushMarker(std::move(m));
}

MarkerIndex ModelBuilder::AddNodeMarker(const std::string& name, BodyIndex body, const std::string& node) {
  RequireOpen();
  RequireUniqueName("marker", name);
  RequireBody(name, body);
  const Body& b = bodies_[static_cast<size_t>(body.value())];
  Marker m;
  m.name = name;
  m.body = body;
  m.node = b.FindNode(node);
  m.offset = b.modal().nodes[static_cast<size_t>(m.node)].position;
  m.position = b.position() + m.offset;
  return PushMarker(std::move(m));
}

MarkerIndex ModelBuilder::AddGroundMarker(const std::string& name, const Vector3& position) {
  RequireOpen();
  RequireUniqueName("marker", name);
  if (!position.allFinite())
    throw ModelError(InvalidField("marker", name, "position", "non-finite", "finite coordinates in m"));
  Marker m;
  m.name = name;
  m.position = position;
  m.offset = position;
  return PushMarker(std::move(m));
}

ForceElementIndex ModelBuilder::AddForceElement(std::shared_ptr<const ForceElement> element) {
  RequireOpen();
  if (!element) throw ModelError("force element: null element");
  RequireUniqueName(element->kind(), element->name());
  for (size_t i = 0; i < element->markers().size(); ++i) {
    const MarkerIndex m = element->markers()[i];
    if (!m.is_valid() || m.value() >= num_markers())
      throw ModelError(InvalidField(element->kind(), element->name(),
                                    "markers[" + std::to_string(i) + "]", std::to_string(m.value()),
                                    "the index of a marker of this builder"));
  }
  kind_by_name_.emplace(element->name(), "force element");
  elements_.push_back(std::move(element));
  return ForceElementIndex(static_cast<int>(elements_.size()) - 1);
}

// The linear spring-dampers on constant-Jacobian markers into K, C and p (see
// AssembledLinearForces). Exact zeros (a mortar spring has only kz, a slab marker no x row) are
// left out, so K and C keep the sparsity of what is coupled.
void ModelBuilder::AssembleLinearForces(Model& m) {
  AssembledLinearForces& lf = m.linear_forces_;
  const int n = m.num_coordinates_;
  std::vector<Eigen::Triplet<double>> tk, tc, tk_eval, tc_eval;
  lf.preload = VectorX::Zero(n);
  lf.assembled.assign(m.elements_.size(), 0);
  std::vector<char> marker_needed(m.markers_.size(), 0);
  std::vector<int> block_of_body(m.bodies_.size(), -1);
  auto body_block = [&](const Marker& mk) -> AssembledLinearForces::BodyBlock& {
    int& k = block_of_body[static_cast<size_t>(mk.body.value())];
    if (k < 0) {
      k = static_cast<int>(lf.body_blocks.size());
      lf.body_blocks.push_back({mk.dof_offset, MatrixX::Zero(mk.num_dofs, mk.num_dofs),
                                MatrixX::Zero(mk.num_dofs, mk.num_dofs)});
    }
    return lf.body_blocks[static_cast<size_t>(k)];
  };
  std::vector<int> coupling_of_body(m.bodies_.size(), -1);
  std::vector<std::vector<Eigen::RowVectorXd>> coupling_rows;  // per coupling: its rows g_a
  auto coupling = [&](const Marker& mk) -> AssembledLinearForces::Coupling& {
    int& k = coupling_of_body[static_cast<size_t>(mk.body.value())];
    if (k < 0) {
      k = static_cast<int>(lf.couplings.size());
      AssembledLinearForces::Coupling cp;
      cp.offset = mk.dof_offset;
      cp.size = mk.num_dofs;
      cp.other_start.push_back(0);
      lf.couplings.push_back(std::move(cp));
      coupling_rows.emplace_back();
    }
    return lf.couplings[static_cast<size_t>(k)];
  };
  for (size_t e = 0; e < m.elements_.size(); ++e) {
    const ForceElement& el = *m.elements_[e];
    const auto* sd = dynamic_cast<const SpringDamper*>(&el);
    const auto* cf = dynamic_cast<const ConstantForce*>(&el);
    bool constant = sd != nullptr || cf != nullptr;
    for (MarkerIndex mi : el.markers()) constant = constant && m.markers_[static_cast<size_t>(mi.value())].moving < 0;
    if (!constant) {
      lf.dynamic_elements.push_back(static_cast<int>(e));
      const int slot0 = m.element_wrench_offsets_[e];
      for (size_t k = 0; k < el.markers().size(); ++k) {
        lf.dynamic_slots.push_back(slot0 + static_cast<int>(k));
        marker_needed[static_cast<size_t>(el.markers()[k].value())] = 1;
      }
      continue;
    }
    lf.assembled[e] = 1;
    if (cf) {  // a constant load: p += J^T w0
      const Marker& mk = m.markers_[static_cast<size_t>(el.markers()[0].value())];
      if (mk.num_dofs == 0) continue;
      const Eigen::Map<const MatrixX> j(m.jacobian_pool_.data() + mk.jacobian_offset, 6, mk.num_dofs);
      lf.preload.segment(mk.dof_offset, mk.num_dofs) += j.transpose() * cf->wrench();
      continue;
    }
    const SpringDamperParams& p = sd->params();
    const double sign[2] = {-1.0, 1.0};  // d = u_j - u_i
    for (int a = 0; a < 2; ++a) {
      const Marker& ma = m.markers_[static_cast<size_t>(el.markers()[static_cast<size_t>(a)].value())];
      if (ma.num_dofs == 0) continue;
      const Eigen::Map<const MatrixX> ja(m.jacobian_pool_.data() + ma.jacobian_offset, 6, ma.num_dofs);
      lf.preload.segment(ma.dof_offset, ma.num_dofs) += sign[a] * (ja.transpose() * p.preload);
      for (int b = 0; b < 2; ++b) {
        const Marker& mb = m.markers_[static_cast<size_t>(el.markers()[static_cast<size_t>(b)].value())];
        if (mb.num_dofs == 0) continue;
        const Eigen::Map<const MatrixX> jb(m.jacobian_pool_.data() + mb.jacobian_offset, 6, mb.num_dofs);
        const double s = sign[a] * sign[b];
        const MatrixX kab = s * (ja.transpose() * p.stiffness.asDiagonal() * jb);
        const MatrixX cab = s * (ja.transpose() * p.damping.asDiagonal() * jb);
        if (ma.body.is_valid() && ma.body == mb.body) {
          AssembledLinearForces::BodyBlock& block = body_block(ma);
          block.stiffness += kab;
          block.damping += cab;
          continue;
        }
        // a cross term with a body of many coordinates: a Coupling row per axis (once, a < b)
        const bool coupled = a != b && ((ma.body.is_valid() && ma.num_dofs >= lf.kCouplingMinDofs) ||
                                        (mb.body.is_valid() && mb.num_dofs >= lf.kCouplingMinDofs));
        if (coupled && a < b) {
          const bool first_is_body = ma.body.is_valid() && ma.num_dofs >= lf.kCouplingMinDofs;
          const Marker& body = first_is_body ? ma : mb;
          const Marker& other = first_is_body ? mb : ma;
          const Eigen::Map<const MatrixX>& jbody = first_is_body ? ja : jb;
          const Eigen::Map<const MatrixX>& jother = first_is_body ? jb : ja;
          AssembledLinearForces::Coupling& cp = coupling(body);
          for (int x = 0; x < 6; ++x) {
            if (p.stiffness[x] == 0.0 && p.damping[x] == 0.0) continue;
            if (jbody.row(x).squaredNorm() == 0.0 || jother.row(x).squaredNorm() == 0.0) continue;
            coupling_rows[static_cast<size_t>(&cp - lf.couplings.data())].push_back(jbody.row(x));
            cp.stiffness.conservativeResize(cp.stiffness.size() + 1);
            cp.damping.conservativeResize(cp.damping.size() + 1);
            cp.stiffness[cp.stiffness.size() - 1] = p.stiffness[x];
            cp.damping[cp.damping.size() - 1] = p.damping[x];
            for (int c = 0; c < other.num_dofs; ++c)
              if (jother(x, c) != 0.0) {
                cp.other_index.push_back(other.dof_offset + c);
                cp.other_value.push_back(jother(x, c));
              }
            cp.other_start.push_back(static_cast<int>(cp.other_index.size()));
          }
        }
        for (int c = 0; c < mb.num_dofs; ++c)
          for (int r = 0; r < ma.num_dofs; ++r) {
            if (kab(r, c) != 0.0) tk.emplace_back(ma.dof_offset + r, mb.dof_offset + c, kab(r, c));
            if (cab(r, c) != 0.0) tc.emplace_back(ma.dof_offset + r, mb.dof_offset + c, cab(r, c));
            if (coupled) continue;  // in a Coupling for stage 3
            if (kab(r, c) != 0.0) tk_eval.emplace_back(ma.dof_offset + r, mb.dof_offset + c, kab(r, c));
            if (cab(r, c) != 0.0) tc_eval.emplace_back(ma.dof_offset + r, mb.dof_offset + c, cab(r, c));
          }
      }
    }
  }
  lf.stiffness.resize(n, n);
  lf.stiffness.setFromTriplets(tk.begin(), tk.end());
  lf.damping.resize(n, n);
  lf.damping.setFromTriplets(tc.begin(), tc.end());
  // K and C for stage 3 on one pattern, the union of theirs (an entry the other lacks stored as
  // zero), so that K q + C v is one pass over the rows
  const size_t k_entries = tk_eval.size(), c_entries = tc_eval.size();
  for (size_t e = 0; e < c_entries; ++e) tk_eval.emplace_back(tc_eval[e].row(), tc_eval[e].col(), 0.0);
  for (size_t e = 0; e < k_entries; ++e) tc_eval.emplace_back(tk_eval[e].row(), tk_eval[e].col(), 0.0);
  lf.evaluation_stiffness.resize(n, n);
  lf.evaluation_stiffness.setFromTriplets(tk_eval.begin(), tk_eval.end());
  lf.evaluation_damping.resize(n, n);
  lf.evaluation_damping.setFromTriplets(tc_eval.begin(), tc_eval.end());
  lf.evaluation_stiffness.makeCompressed();
  lf.evaluation_damping.makeCompressed();
  if (lf.evaluation_stiffness.nonZeros() != lf.evaluation_damping.nonZeros())
    throw std::logic_error("model builder: the assembled K and C of stage 3 differ in pattern");
  for (size_t k = 0; k < lf.couplings.size(); ++k) {
    AssembledLinearForces::Coupling& cp = lf.couplings[k];
    cp.rows.resize(static_cast<int>(coupling_rows[k].size()), cp.size);
    for (size_t r = 0; r < coupling_rows[k].size(); ++r) cp.rows.row(static_cast<int>(r)) = coupling_rows[k][r];
  }
  for (size_t i = 0; i < marker_needed.size(); ++i)
    if (marker_needed[i]) lf.dynamic_markers.push_back(static_cast<int>(i));
  std::sort(lf.body_blocks.begin(), lf.body_blocks.end(),
            [](const auto& a, const auto& b) { return a.offset < b.offset; });
}

std::shared_ptr<const Model> ModelBuilder::Finalize() {
  RequireOpen();
  if (bodies_.empty() && structures_.empty())
    throw ModelError("model: no bodies: expected at least one body or structure");
  ResolveTravel();
  finalized_ = true;
  std::shared_ptr<Model> model(new Model());
  Model& m = *model;
  m.gravity_ = gravity_;
  m.bodies_ = std::move(bodies_);
  m.structures_ = std::move(structures_);
  m.markers_ = std::move(markers_);
  m.moving_markers_ = std::move(moving_markers_);
  m.elements_ = std::move(elements_);

  // Coordinates: bodies in the order they were added.
  int offset = 0;
  for (size_t b = 0; b < m.bodies_.size(); ++b) {
    const Body& body = m.bodies_[b];
    m.body_by_name_[body.name()] = static_cast<int>(b);
    m.body_offsets_.push_back(offset);
    for (const std::string& c : body.CoordinateNames()) {
      const std::string full = body.name() + "." + c;
      m.coordinate_by_name_[full] = static_cast<int>(m.coordinate_names_.size());
      m.coordinate_names_.push_back(full);
      m.coordinate_owner_.push_back(body.name());
    }
    offset += body.num_dofs();
  }
  for (size_t s = 0; s < m.structures_.size(); ++s) {
    const Structure& st = m.structures_[s];
    m.structure_by_name_[st.name()] = static_cast<int>(s);
    m.structure_offsets_.push_back(offset);
    for (const std::string& c : st.coordinate_names()) {
      const std::string full = st.name() + "." + c;
      if (!m.coordinate_by_name_.emplace(full, static_cast<int>(m.coordinate_names_.size())).second)
        throw ModelError(InvalidField("structure", st.name(), "coordinate_names", "'" + c + "'",
                                      "unique coordinate names"));
      m.coordinate_names_.push_back(full);
      m.coordinate_owner_.push_back(st.name());
    }
    offset += st.num_dofs();
  }
  m.num_coordinates_ = offset;

  // Mass blocks and their inverses (one block per body).
  m.gravity_force_ = VectorX::Zero(m.num_coordinates_);
  m.frame_inertia_force_ = VectorX::Zero(m.num_coordinates_);
  m.travel_ = *travel_;
  for (const auto& [index, radius] : travelling_bodies_) {
    const Body& body = m.bodies_.at(static_cast<size_t>(index.value()));
    const int offset = m.body_offsets_.at(static_cast<size_t>(index.value()));
    for (size_t a = 0; a < body.rigid_dofs().size(); ++a) {
      if (body.rigid_dofs()[a] == 0) m.frame_inertia_force_[offset + static_cast<int>(a)] = -body.mass();
      if (body.rigid_dofs()[a] == 4 && radius > 0.0)
        m.frame_inertia_force_[offset + static_cast<int>(a)] = body.inertia()(1, 1) / radius;
    }
  }
  for (size_t b = 0; b < m.bodies_.size(); ++b) {
    const Body& body = m.bodies_[b];
    MassBlock block;
    block.offset = m.body_offsets_[b];
    block.size = body.num_dofs();
    block.inverse_offset = static_cast<int>(m.inverse_mass_pool_.size());
    if (block.size == 0) continue;
    const MatrixX mass = body.MassMatrix();
    Eigen::LLT<MatrixX> llt(mass);
    if (llt.info() != Eigen::Success)
      throw ModelError(InvalidField("body", body.name(), "inertia", "singular mass matrix",
                                    "a positive definite mass matrix"));
    const MatrixX inverse = llt.solve(MatrixX::Identity(block.size, block.size));
    m.inverse_mass_pool_.insert(m.inverse_mass_pool_.end(), inverse.data(),
                                inverse.data() + inverse.size());
    m.mass_blocks_.push_back(block);
    m.gravity_force_.segment(block.offset, block.size) = body.GravityForce(gravity_);
    if (body.is_modal()) {
      ModalCoordinates mc;
      mc.body = BodyIndex(static_cast<int>(b));
      mc.offset = block.offset + static_cast<int>(body.rigid_dofs().size());
      const VectorX omega = 2.0 * M_PI * body.modal().frequencies;
      mc.stiffness = omega.array().square();
      mc.damping = 2.0 * body.modal().damping_ratios.cwiseProduct(omega);
      m.modal_coordinates_.push_back(mc);
    }
  }

  for (size_t s = 0; s < m.structures_.size(); ++s) {
    const Structure& st = m.structures_[s];
    MassBlock block;
    block.offset = m.structure_offsets_[s];
    block.size = st.num_dofs();
    block.inverse_offset = static_cast<int>(m.inverse_mass_pool_.size());
    if (st.lumped()) {
      block.diagonal = true;
      for (int i = 0; i < st.num_dofs(); ++i) m.inverse_mass_pool_.push_back(1.0 / st.mass()[i]);
    } else {
      block.consistent = static_cast<int>(s);
    }
    m.mass_blocks_.push_back(block);
    m.gravity_force_.segment(block.offset, block.size) = st.GravityForce(gravity_);
  }

  // Markers: constant Jacobians.
  for (size_t i = 0; i < m.markers_.size(); ++i) {
    Marker& mk = m.markers_[i];
    m.marker_by_name_[mk.name] = static_cast<int>(i);
    mk.jacobian_offset = static_cast<int>(m.jacobian_pool_.size());
    if (mk.moving >= 0) {  // Jacobian and coordinates live in the Workspace
      mk.dof_offset = m.structure_offsets_[static_cast<size_t>(mk.structure.value())];
      mk.num_dofs = 2 * m.structures_[static_cast<size_t>(mk.structure.value())].line().stride;
      continue;
    }
    if (mk.structure.is_valid()) {
      const Structure& st = m.structures_[static_cast<size_t>(mk.structure.value())];
      const auto [first, count] = st.NodeRange(mk.structure_node);
      mk.dof_offset = m.structure_offsets_[static_cast<size_t>(mk.structure.value())] + first;
      mk.num_dofs = count;
      const MatrixX j = st.NodeJacobian(mk.structure_node);
      m.jacobian_pool_.insert(m.jacobian_pool_.end(), j.data(), j.data() + j.size());
      continue;
    }
    if (!mk.body.is_valid()) {
      mk.num_dofs = 0;
      continue;
    }
    const Body& body = m.bodies_[static_cast<size_t>(mk.body.value())];
    mk.dof_offset = m.body_offsets_[static_cast<size_t>(mk.body.value())];
    mk.num_dofs = body.num_dofs();
    const MatrixX j = mk.node >= 0 ? body.NodeJacobian(mk.node) : body.PointJacobian(mk.offset);
    m.jacobian_pool_.insert(m.jacobian_pool_.end(), j.data(), j.data() + j.size());
  }

  // Force elements: their internal states, outputs and wrench slots.
  for (size_t e = 0; e < m.elements_.size(); ++e) {
    const ForceElement& el = *m.elements_[e];
    m.element_by_name_[el.name()] = static_cast<int>(e);
    m.element_state_offsets_.push_back(m.num_internal_states_);
    m.element_output_offsets_.push_back(m.num_element_outputs_);
    m.element_wrench_offsets_.push_back(m.num_wrench_slots_);
    for (const std::string& s : el.internal_state_names()) {
      const std::string full = el.name() + "." + s;
      m.internal_state_by_name_[full] = static_cast<int>(m.internal_state_names_.size());
      m.internal_state_names_.push_back(full);
      m.internal_state_owner_.push_back(el.name());
    }
    const auto& mk = el.markers();
    bool consecutive = !mk.empty();
    for (size_t i = 0; i < mk.size(); ++i) {
      m.slot_markers_.push_back(mk[i].value());
      consecutive = consecutive && mk[i].value() == mk[0].value() + static_cast<int>(i);
    }
    m.element_consecutive_markers_.push_back(consecutive ? mk[0].value() : -1);
    m.num_internal_states_ += el.num_internal_states();
    m.num_element_outputs_ += el.num_outputs();
    m.num_wrench_slots_ += static_cast<int>(el.markers().size());
  }
  AssembleLinearForces(m);
  m.constant_jacobian_ = CalcConstantJacobian(m);
  return model;
}

}  // namespace raildyn
