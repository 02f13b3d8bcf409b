#include "raildyn/integrate/imex_newmark.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Geometry>

#include "raildyn/integrate/linear_blocks.hpp"
#include "raildyn/model/errors.hpp"
#include "raildyn/model/evaluate.hpp"

namespace raildyn {

ImexNewmarkIntegrator::ImexNewmarkIntegrator(std::shared_ptr<const Model> model, const IntegratorOptions& options)
    : FixedStepIntegrator(std::move(model), options) {
  const double beta = options_.beta, gamma = options_.gamma;
  if (!(std::isfinite(gamma) && gamma >= 0.5 && gamma <= 1.0))
    throw ModelError(InvalidField("integrator", "imex_newmark", "gamma", FormatNumber(gamma), "0.5 <= gamma <= 1"));
  if (!(std::isfinite(beta) && beta >= 0.5 * gamma - 1e-12 && beta <= 1.0))
    throw ModelError(InvalidField("integrator", "imex_newmark", "beta", FormatNumber(beta),
                                  "gamma / 2 <= beta <= 1 (unconditional stability of the implicit part)"));
  ws_ = model_->MakeWorkspace();
  if (options_.profile) ws_.timing = &stage_times_;
  a_ = VectorX::Zero(model_->num_coordinates());
  g_ = VectorX::Zero(model_->num_internal_states());
  const double h = step();
  const auto add_block = [&](const LinearBlock& lb, bool group) {
    const Sparse lhs = lb.mass + (gamma * h) * lb.damping + (beta * h * h) * lb.stiffness;
    const auto failed = [&]() {
      return SolverError(std::string("imex_newmark: the iteration matrix of the ") + (group ? "stiff group '" : "linear track block '") +
                         lb.name + "' (M + gamma h C + beta h^2 K) could not be factorised: expected its mass, damping and "
                         "stiffness positive semi-definite");
    };
    Block b;
    b.coordinates = lb.coordinates;
    b.offset = lb.coordinates.front();
    b.size = lb.size();
    b.contiguous = lb.contiguous();
    b.structures = lb.structures;
    b.bodies = lb.bodies;
    b.group = group;
    if (lb.structures > 0 && SymmetricBand::FromSparse(lhs, kMaxBandwidth, b.band)) {
      if (!b.band.FactorCholesky()) throw failed();
    } else if (lb.size() <= kDenseLimit) {
      const Eigen::LLT<MatrixX> llt{MatrixX(lhs)};
      if (llt.info() != Eigen::Success) throw failed();
      b.inverse = llt.solve(MatrixX::Identity(lb.size(), lb.size()));
      b.solution = VectorX::Zero(lb.size());
    } else {
      b.sparse = std::make_unique<Eigen::SimplicialLDLT<Sparse>>(lhs);
      if (b.sparse->info() != Eigen::Success) throw failed();
    }
    if (!b.contiguous) {
      b.local.assign(static_cast<size_t>(model_->num_coordinates()), -1);
      for (int i = 0; i < b.size; ++i) b.local[static_cast<size_t>(b.coordinates[static_cast<size_t>(i)])] = i;
    }
    blocks_.push_back(std::move(b));
  };
  for (const LinearBlock& lb : LinearTrackBlocks(*model_, options_.implicit_track)) add_block(lb, false);
  std::vector<char> implicit(static_cast<size_t>(model_->num_coordinates()), 0);  // in a track block
  for (const Block& b : blocks_)
    for (int c : b.coordinates) implicit[static_cast<size_t>(c)] = 1;
  if (options_.implicit_stiff_couplings)
    for (const LinearBlock& lb : StiffBodyGroups(*model_, h, beta, gamma, implicit, kDenseLimit)) add_block(lb, true);
  rhs_ = VectorX::Zero(model_->num_coordinates());
  // the mass blocks whose coordinates all lie in implicit blocks (the track's and the stiff groups'):
  // the evaluation leaves them
  std::vector<int> block_of(static_cast<size_t>(model_->num_coordinates()), -1);
  for (size_t bi = 0; bi < blocks_.size(); ++bi)
    for (int c : blocks_[bi].coordinates) block_of[static_cast<size_t>(c)] = static_cast<int>(bi);
  for (const MassBlock& mb : model_->mass_blocks()) {
    bool all = true;
    for (int i = mb.offset; i < mb.offset + mb.size; ++i) all = all && block_of[static_cast<size_t>(i)] >= 0;
    skip_mass_blocks_.push_back(all ? 1 : 0);
  }
  // the contacts (dynamic elements on moving markers) on each block's structures, and the bodies
  // on their far side (implicit_contacts)
  if (!options_.implicit_track) {
    BuildCouplings();
    return;
  }
  const auto& slot_markers = model_->slot_markers();
  std::vector<int> slot_element(slot_markers.size(), -1);
  for (size_t e = 0; e < model_->force_elements().size(); ++e) {
    const ForceElementIndex index(static_cast<int>(e));
    const int first = model_->element_wrench_offset(index);
    for (size_t k = 0; k < model_->force_element(index).markers().size(); ++k)
      slot_element[static_cast<size_t>(first) + k] = static_cast<int>(e);
  }
  const auto& mass_blocks = model_->mass_blocks();
  const auto partner_of = [&](int slot, ContactSlot& c) {
    const ForceElementIndex e(slot_element[static_cast<size_t>(slot)]);
    const int first = model_->element_wrench_offset(e), local = slot - first;
    const int markers = static_cast<int>(model_->force_element(e).markers().size());
    c.sign = local == 1 ? 1.0 : -1.0;
    if (!options_.implicit_contacts || markers < 2 || local > 1) return;
    const int other = first + (local == 0 ? 1 : 0);
    const Marker& pm = model_->marker(MarkerIndex(slot_markers[static_cast<size_t>(other)]));
    if (pm.moving >= 0 || pm.num_dofs == 0 || pm.num_dofs > kPartnerMaxColumns) return;
    for (size_t mb = 0; mb < mass_blocks.size(); ++mb) {
      const MassBlock& blk = mass_blocks[mb];
      if (pm.dof_offset < blk.offset || pm.dof_offset + pm.num_dofs > blk.offset + blk.size) continue;
      if (blk.consistent >= 0 || blk.size > kDenseLimit) return;
      // its system: a stiff group (solved with its A_G^-1), else its own mass block
      const int group = block_of[static_cast<size_t>(pm.dof_offset)];
      if (group >= 0 && !blocks_[static_cast<size_t>(group)].group) return;  // on the track
      for (int i = pm.dof_offset; i < pm.dof_offset + pm.num_dofs; ++i)
        if (block_of[static_cast<size_t>(i)] != group) return;
      const int key = group >= 0 ? static_cast<int>(mass_blocks.size()) + group : static_cast<int>(mb);
      int p = 0;
      while (p < static_cast<int>(partners_.size()) && partners_[static_cast<size_t>(p)].key != key) ++p;
      if (p == static_cast<int>(partners_.size())) {
        Partner pt;
        pt.key = key;
        if (group >= 0) {
          const Block& g = blocks_[static_cast<size_t>(group)];
          pt.coordinates = g.coordinates;
          pt.inverse = g.inverse;
        } else {
          for (int i = blk.offset; i < blk.offset + blk.size; ++i) pt.coordinates.push_back(i);
          pt.inverse = blk.diagonal ? MatrixX(model_->InverseMassDiagonal(static_cast<int>(mb)).asDiagonal())
                                    : MatrixX(model_->InverseMassBlock(static_cast<int>(mb)));
        }
        partners_.push_back(std::move(pt));
      }
      const Partner& pt = partners_[static_cast<size_t>(p)];
      c.partner_first = static_cast<int>(std::find(pt.coordinates.begin(), pt.coordinates.end(), pm.dof_offset) - pt.coordinates.begin());
      c.partner_slot = other;
      c.partner = p;
      return;
    }
  };
  int capacity = 0;
  for (int slot : model_->linear_forces().dynamic_slots) {
    const Marker& mk = model_->marker(MarkerIndex(slot_markers[static_cast<size_t>(slot)]));
    if (mk.moving < 0) continue;
    const int first = model_->structure_offset(model_->moving_markers()[static_cast<size_t>(mk.moving)].structure);
    for (Block& b : blocks_) {
      if (b.Local(first) < 0) continue;
      ContactSlot c;
      c.slot = slot;
      c.moving = mk.moving;
      partner_of(slot, c);
      b.contact_slots.push_back(c);
      capacity += 6;
    }
  }
  for (Block& b : blocks_) {
    if (b.contact_slots.empty()) continue;
    any_contacts_ = true;
    b.rhs = VectorX::Zero(b.size);
    b.column = VectorX::Zero(b.size);
    for (ContactSlot& c : b.contact_slots) {
      c.weights = VectorX::Zero(kLineMaxColumns);
      c.influence_rows.assign(kLineMaxColumns, 0);
    }
  }
  BuildInfluenceTables();
  terms_.assign(static_cast<size_t>(capacity), Term());
  term_values_ = MatrixX::Zero(kLineMaxColumns, capacity);
  partner_values_ = MatrixX::Zero(kPartnerMaxColumns, capacity);
  partner_w_ = MatrixX::Zero(kDenseLimit, capacity);
  s_ = MatrixX::Zero(capacity, capacity);
  w_ = MatrixX::Zero(capacity, capacity);
  y_ = VectorX::Zero(capacity);
  b_ = u_ = r_ = d_ = z_ = root_ = VectorX::Zero(capacity);
  closed_.assign(static_cast<size_t>(capacity), 0);
  BuildCouplings();
}

// The blocks are solved in sequence: those without contacts (slabs, stiff groups) in their order,
// then those with contacts (the rails, in SolveContacts). With sequential_blocks each block's
// right-hand side is corrected by the linear couplings to the blocks solved before it,
//   r_b = f~_b - sum_{j before b} (beta h^2 K_bj + gamma h C_bj) a_j,
// so that those forces act at t_{n+1} on b (they are linear: f(q~) - K beta h^2 a - C gamma h a =
// f(q_{n+1}, v_{n+1})), and at the predictor on the block solved first: one block Gauss-Seidel
// sweep. K, C are the model's constant Jacobian (the assembled linear elements).
void ImexNewmarkIntegrator::BuildCouplings() {
  if (!options_.sequential_blocks) return;
  const double h = step(), kq = options_.beta * h * h, kv = options_.gamma * h;
  const int n = model_->num_coordinates();
  std::vector<int> order(static_cast<size_t>(n), -1);  // each coordinate's block's place in the sequence
  int place = 0;  // the blocks with contacts last, all at one place: SolveContacts solves them together
  for (const Block& b : blocks_)
    if (b.contact_slots.empty()) {
      for (int c : b.coordinates) order[static_cast<size_t>(c)] = place;
      ++place;
    }
  for (const Block& b : blocks_)
    if (!b.contact_slots.empty())
      for (int c : b.coordinates) order[static_cast<size_t>(c)] = place;
  const ConstantJacobian& jac = model_->constant_jacobian();
  for (Block& b : blocks_) {
    const int mine = order[static_cast<size_t>(b.coordinates.front())];
    // (row in b, column in q) -> value, then one dense piece per earlier block: its rows with
    // entries by its columns with entries (a rail's pads over one slab by the slab's modes)
    std::vector<std::pair<std::pair<int, int>, double>> entries;
    for (const auto* matrix : {&jac.stiffness, &jac.damping}) {
      const double factor = matrix == &jac.stiffness ? kq : kv;
      for (int c = 0; c < matrix->outerSize(); ++c) {
        const int other = order[static_cast<size_t>(c)];
        if (other < 0 || other >= mine) continue;
        for (Sparse::InnerIterator it(*matrix, c); it; ++it) {
          const int row = b.Local(static_cast<int>(it.row()));
          if (row >= 0 && it.value() != 0.0) entries.push_back({{row, c}, factor * it.value()});
        }
      }
    }
    std::vector<int> sources;
    for (const auto& e : entries) {
      const int source = order[static_cast<size_t>(e.first.second)];
      if (std::find(sources.begin(), sources.end(), source) == sources.end()) sources.push_back(source);
    }
    for (int source : sources) {
      Coupling piece;
      for (const auto& e : entries) {
        if (order[static_cast<size_t>(e.first.second)] != source) continue;
        piece.rows.push_back(e.first.first);
        piece.columns.push_back(e.first.second);
      }
      for (auto* v : {&piece.rows, &piece.columns}) {
        std::sort(v->begin(), v->end());
        v->erase(std::unique(v->begin(), v->end()), v->end());
      }
      piece.values = MatrixX::Zero(static_cast<Eigen::Index>(piece.rows.size()), static_cast<Eigen::Index>(piece.columns.size()));
      for (const auto& e : entries) {
        if (order[static_cast<size_t>(e.first.second)] != source) continue;
        const auto r = std::lower_bound(piece.rows.begin(), piece.rows.end(), e.first.first) - piece.rows.begin();
        const auto c = std::lower_bound(piece.columns.begin(), piece.columns.end(), e.first.second) - piece.columns.begin();
        piece.values(r, c) += e.second;
      }
      piece.contiguous = piece.columns.back() - piece.columns.front() + 1 == static_cast<int>(piece.columns.size());
      piece.gathered = VectorX::Zero(static_cast<Eigen::Index>(piece.columns.size()));
      piece.product = VectorX::Zero(static_cast<Eigen::Index>(piece.rows.size()));
      couplings_ += static_cast<int>(piece.values.size());
      b.couplings.push_back(std::move(piece));
    }
  }
}

void ImexNewmarkIntegrator::Block::Couple(const VectorX& a, double* x) {
  for (Coupling& c : couplings) {
    const int n = static_cast<int>(c.columns.size());
    if (c.contiguous) {
      c.product.noalias() = c.values * a.segment(c.columns.front(), n);
    } else {
      for (int k = 0; k < n; ++k) c.gathered[k] = a[c.columns[static_cast<size_t>(k)]];
      c.product.noalias() = c.values * c.gathered;
    }
    for (size_t r = 0; r < c.rows.size(); ++r) x[c.rows[r]] -= c.product[static_cast<Eigen::Index>(r)];
  }
}

int ImexNewmarkIntegrator::Block::Local(int global) const {
  if (contiguous) return global >= offset && global < offset + size ? global - offset : -1;
  return local[static_cast<size_t>(global)];
}

void ImexNewmarkIntegrator::Block::Solve(double* x) {
  Eigen::Map<VectorX> r(x, size);
  if (!band.empty()) {
    band.SolveInPlace(x);
  } else if (!sparse) {
    solution.noalias() = inverse * r;
    r = solution;
  } else {
    solution.noalias() = sparse->solve(r);
    r = solution;
  }
}

namespace {

// A contact's influence columns A_b^-1 E: size x columns, stored by rows
Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> RowMajorMap(const double* data,
                                                                                              int rows, int columns) {
  return {data, rows, columns};
}

// xi^(e - 1) for xi > 0: a square root for Hertz's e = 3/2 (a third of std::pow's time)
inline double PowerLess1(double xi, double e) { return e == 1.5 ? std::sqrt(xi) : std::pow(xi, e - 1.0); }

// The direction of a MarkerStiffness's axis in its marker's motion: [n_a; offset x n_a] for a
// translation (n_a the row of its axes), e_a for a rotation.
Vector6 TangentDirection(const MarkerStiffness& k, int axis) {
  Vector6 d = Vector6::Zero();
  if (axis >= 3) {
    d[axis] = 1.0;
    return d;
  }
  const Vector3 n = k.axes.row(axis).transpose();
  d.head<3>() = n;
  d.tail<3>() = k.offset.cross(n);
  return d;
}

}  // namespace

// With the contacts' tangents kappa_t g_t g_t^T (kappa_t = beta h^2 k_t + gamma h c_t; g_t on the
// rail's coordinates, J_t^T d_t with J_t the moving marker's Jacobian now, less the body's
// J_w^T d_w where the element gives its other side), every block with contacts and the bodies on
// their far side solve (A + G K G^T) a = r, A = blockdiag(A_b, M_w), by the Sherman-Morrison-
// Woodbury identity:
//   x = A^-1 r,   (K^-1 + G^T A^-1 G) y = G^T x,   a = x - A^-1 G y
// A block's part of A^-1 G lies in the span of A_b^-1 E, E the unit columns of the contacts'
// moving elements' rows: A_b is constant, so each block keeps them for every element of its
// rails, computed once (BuildInfluenceTables), and a contact points at its element's; a step costs one banded solve of
// one right-hand side per block and, per contact in touch, a product with its few columns. A body's M_w^-1 r_w is its explicit acceleration, already in a_.
// W = G^T A^-1 G is assembled in w_; K^-1 + W is symmetric positive definite (A^-1 is), its
// Cholesky factor formed in s_, or, with power-law terms, SolvePowerLaws solves the terms' forces.
// Writes a into a_.
void ImexNewmarkIntegrator::SolveContacts(double beta_h2, double gamma_h) {
  const auto& slot_markers = model_->slot_markers();
  const double* pool = model_->jacobian_data();
  int m = 0;
  bool any_power_law = false;
  for (int bi = 0; bi < static_cast<int>(blocks_.size()); ++bi) {
    Block& b = blocks_[static_cast<size_t>(bi)];
    b.first_term = m;
    for (int ci = 0; ci < static_cast<int>(b.contact_slots.size()); ++ci) {
      ContactSlot& c = b.contact_slots[static_cast<size_t>(ci)];
      const MarkerStiffness& k = ws_.element_stiffness[static_cast<size_t>(c.slot)];
      const size_t mm = static_cast<size_t>(c.moving);
      const int first = ws_.moving_first[mm], columns = ws_.moving_columns[mm];
      for (int axis = 0; axis < 6; ++axis) {
        const double kappa = beta_h2 * k.stiffness[axis] + gamma_h * k.damping[axis];
        const bool power_law = k.exponent[axis] > 0.0 && k.coefficient[axis] > 0.0;  // open or closed
        if (!(kappa > 0.0) && !power_law) continue;
        const Eigen::Matrix<double, 1, kLineMaxColumns> row = TangentDirection(k, axis).transpose() * ws_.moving_jacobians[mm];
        const auto rail = row.head(columns);  // evaluated once: the norm and the term's values read it
        if (rail.squaredNorm() == 0.0) continue;
        if (c.influence_first != first || c.influence_columns != columns) UpdateInfluence(b, c, first, columns);
        Term& t = terms_[static_cast<size_t>(m)];
        t = Term();
        t.kappa = kappa;
        t.block = bi;
        t.contact = ci;
        t.first = first;
        t.columns = columns;
        if (power_law) {
          t.beta_h2 = beta_h2;
          t.coefficient = k.coefficient[axis];
          t.damping_h = gamma_h * k.damping[axis];
          t.approach = k.approach[axis];
          t.exponent = k.exponent[axis];
          t.force = t.approach > 0.0 ? t.coefficient * t.approach * PowerLess1(t.approach, t.exponent) : 0.0;
          any_power_law = true;
        }
        term_values_.col(m).head(columns) = c.sign * rail.transpose();
        if (c.partner >= 0) {
          const MarkerStiffness& kp = ws_.element_stiffness[static_cast<size_t>(c.partner_slot)];
          if (kp.stiffness[axis] > 0.0 || kp.damping[axis] > 0.0 || power_law) {
            const Marker& pm = model_->marker(MarkerIndex(slot_markers[static_cast<size_t>(c.partner_slot)]));
            const Vector6 d = TangentDirection(kp, axis);
            t.partner = c.partner;
            t.partner_first = c.partner_first;
            t.partner_columns = pm.num_dofs;
            for (int p = 0; p < pm.num_dofs; ++p)
              partner_values_(p, m) = -c.sign * Eigen::Map<const Vector6>(pool + pm.jacobian_offset + 6 * p).dot(d);
          }
        }
        ++m;
      }
    }
    b.step_terms = m - b.first_term;
    b.terms = std::max(b.terms, b.step_terms);
  }
  for (int i = 0; i < m; ++i) w_.row(i).head(i + 1).setZero();  // W = G^T A^-1 G (lower)
  // the blocks' parts: x_b = A_b^-1 r_b, G^T x, and G^T A^-1 G from the influence columns
  for (Block& b : blocks_) {
    if (b.contact_slots.empty()) continue;
    double* x = b.rhs.data();
    for (int i = 0; i < b.size; ++i) x[i] = ws_.f_total[b.coordinates[static_cast<size_t>(i)]];
    b.Couple(a_, x);
    if (!b.band.empty()) b.original = b.rhs;  // for the second solve, a = A^-1 (r - G y)
    b.Solve(x);
    for (int i = b.first_term; i < b.first_term + b.step_terms; ++i) {
      const Term& ti = terms_[static_cast<size_t>(i)];
      const ContactSlot& ci = b.contact_slots[static_cast<size_t>(ti.contact)];
      double gx = 0.0;
      for (int p = 0; p < ti.columns; ++p) gx += term_values_(p, i) * x[ci.influence_rows[static_cast<size_t>(p)]];
      y_[i] = gx;
      for (int j = b.first_term; j <= i; ++j) {
        const Term& tj = terms_[static_cast<size_t>(j)];
        const double* influence = b.contact_slots[static_cast<size_t>(tj.contact)].influence;  // A_b^-1 E_j, by rows
        double gw = 0.0;
        for (int p = 0; p < ti.columns; ++p) {
          const double* row = influence + static_cast<size_t>(ci.influence_rows[static_cast<size_t>(p)]) * tj.columns;
          double v = 0.0;
          for (int q = 0; q < tj.columns; ++q) v += row[q] * term_values_(q, j);
          gw += term_values_(p, i) * v;
        }
        w_(i, j) += gw;
      }
    }
  }
  // the bodies' parts: w_i = A_w^-1 g_i,w on the body's system (its mass block, or its stiff group:
  // A_G = M_G + gamma h C_G + beta h^2 K_G), S_ij += g_j,w^T w_i, G^T x += g_i,w^T a_w
  for (int i = 0; i < m; ++i) {
    const Term& ti = terms_[static_cast<size_t>(i)];
    if (ti.partner < 0) continue;
    const Partner& pt = partners_[static_cast<size_t>(ti.partner)];
    const int size = static_cast<int>(pt.coordinates.size());
    auto wi = partner_w_.col(i).head(size);
    const auto gi = partner_values_.col(i).head(ti.partner_columns);
    wi.noalias() = pt.inverse.middleCols(ti.partner_first, ti.partner_columns) * gi;
    y_[i] += gi.dot(a_.segment(pt.coordinates[static_cast<size_t>(ti.partner_first)], ti.partner_columns));
    for (int j = 0; j <= i; ++j) {
      const Term& tj = terms_[static_cast<size_t>(j)];
      if (tj.partner != ti.partner) continue;
      w_(i, j) += partner_values_.col(j).head(tj.partner_columns).dot(wi.segment(tj.partner_first, tj.partner_columns));
    }
  }
  // y = (K^-1 + W)^-1 G^T x: the tangents' forces; the power-law terms' by Newton from there
  if (any_power_law) {
    b_.head(m) = y_.head(m);
    SolvePowerLaws(m);
  } else {
    for (int i = 0; i < m; ++i) d_[i] = terms_[static_cast<size_t>(i)].kappa;
    FactorCapacitance(m, d_.data());
    SolveCapacitance(m, y_.data());
  }
  // a = x - A^-1 G y: a banded block by a second solve, a = A_b^-1 (r_b - G_b y) (on the flagship's
  // rails, b = 3, a solve costs less than the products of 16 contacts' influence columns over the
  // whole rail); any other block from the influence columns (A_b^-1 g_t = A_b^-1 E g_t: per contact
  // with terms this step, one product of its columns with the sum of its terms' g_t y_t); then the
  // bodies'
  for (Block& b : blocks_) {
    if (b.contact_slots.empty()) continue;
    for (ContactSlot& c : b.contact_slots) c.active = false;
    const bool resolve = !b.band.empty();
    for (int i = b.first_term; i < b.first_term + b.step_terms; ++i) {
      const Term& ti = terms_[static_cast<size_t>(i)];
      ContactSlot& c = b.contact_slots[static_cast<size_t>(ti.contact)];
      if (resolve) {
        for (int p = 0; p < ti.columns; ++p) b.original[c.influence_rows[static_cast<size_t>(p)]] -= y_[i] * term_values_(p, i);
        continue;
      }
      if (!c.active) c.weights.setZero();
      c.active = true;
      c.weights.head(ti.columns) += y_[i] * term_values_.col(i).head(ti.columns);
    }
    Eigen::Map<VectorX> x(b.rhs.data(), b.size);
    if (resolve) {
      if (b.step_terms > 0) {
        x = b.original;
        b.Solve(x.data());
      }
    } else {
      for (const ContactSlot& c : b.contact_slots)
        if (c.active)
          x.noalias() -= RowMajorMap(c.influence, b.size, c.influence_columns) * c.weights.head(c.influence_columns);
    }
    for (int i = 0; i < b.size; ++i) a_[b.coordinates[static_cast<size_t>(i)]] = x[i];
  }
  for (int i = 0; i < m; ++i) {
    const Term& ti = terms_[static_cast<size_t>(i)];
    if (ti.partner < 0) continue;
    const Partner& pt = partners_[static_cast<size_t>(ti.partner)];
    for (size_t k = 0; k < pt.coordinates.size(); ++k)
      a_[pt.coordinates[k]] -= y_[i] * partner_w_(static_cast<Eigen::Index>(k), i);
  }
}

void ImexNewmarkIntegrator::FactorCapacitance(int m, const double* diagonal) {
  // S = W + diag(1 / diagonal) in the lower triangle of s_, then L L^T in place
  for (int j = 0; j < m; ++j)
    for (int i = j; i < m; ++i) s_(i, j) = w_(i, j) + (i == j ? 1.0 / diagonal[j] : 0.0);
  FactorInPlace(m);
}

void ImexNewmarkIntegrator::FactorInPlace(int m) {
  for (int j = 0; j < m; ++j) {
    double d = s_(j, j);
    for (int k = 0; k < j; ++k) d -= s_(j, k) * s_(j, k);
    s_(j, j) = std::sqrt(d);
    for (int i = j + 1; i < m; ++i) {
      double v = s_(i, j);
      for (int k = 0; k < j; ++k) v -= s_(i, k) * s_(j, k);
      s_(i, j) = v / s_(j, j);
    }
  }
}

void ImexNewmarkIntegrator::SolveCapacitance(int m, double* x) const {
  for (int i = 0; i < m; ++i) {
    double v = x[i];
    for (int k = 0; k < i; ++k) v -= s_(i, k) * x[k];
    x[i] = v / s_(i, i);
  }
  for (int i = m - 1; i >= 0; --i) {
    double v = x[i];
    for (int k = i + 1; k < m; ++k) v -= s_(k, i) * x[k];
    x[i] = v / s_(i, i);
  }
}

// The power-law terms (Hertz contacts) implicit beyond their tangent, open ones included. With
// u = G^T a (each term's approach acceleration: its approach grows by beta h^2 u over the step) and
// y(u) the terms' force increments over their forces at the predicted state (already in r), the
// step's equations reduce to the m terms: R(u) = u + W y(u) - G^T x = 0, W = G^T A^-1 G. A linear
// term has y = kappa u (its tangent); a power-law term
//   y = F(xi0 + beta h^2 u) - F(xi0) + gamma h c u,   F(xi) = C max(xi, 0)^e,
// whose slope D = beta h^2 F'(xi) + gamma h c falls as the contact unloads within the step and
// rises as it loads or closes. (A linearly implicit step takes the tangent at the predicted state
// for the whole step: on a lightly loaded Hertz contact, xi0 comparable to beta h^2 u, that is far
// from the secant, and a contact open at the predicted state met its rail only at the next step,
// as an impact: the flagship's step limit with two-point contact, docs/engine.md.) Newton from
// u = 0 (whose first iterate is the linearly implicit step): (I + W D) du = -R, the closed terms'
// part by Cholesky of I + D^1/2 W_CC D^1/2 and the open ones (D = 0) from it, until every power-law term's
// approach changes by less than 1e-12 m + 1e-9 |xi0|, at most kMaxContactNewton iterations (then
// the last iterate is kept). Leaves the force increments in y_.
void ImexNewmarkIntegrator::SolvePowerLaws(int m) {
  constexpr int kMaxContactNewton = 12;
  auto forces = [&]() {  // y(u) and D(u)
    for (int i = 0; i < m; ++i) {
      const Term& t = terms_[static_cast<size_t>(i)];
      if (t.exponent <= 0.0) {
        y_[i] = t.kappa * u_[i];
        d_[i] = t.kappa;
        continue;
      }
      const double xi = t.approach + t.beta_h2 * u_[i];
      y_[i] = t.damping_h * u_[i] - t.force;
      d_[i] = t.damping_h;
      if (xi > 0.0) {
        const double p = t.coefficient * PowerLess1(xi, t.exponent);
        y_[i] += p * xi;
        d_[i] += t.beta_h2 * t.exponent * p;
      }
    }
  };
  u_.head(m).setZero();
  int iterations = 0;
  for (; iterations < kMaxContactNewton; ++iterations) {
    forces();
    // r = -R = b - u - W y (W symmetric, its lower triangle stored)
    for (int i = 0; i < m; ++i) {
      double v = u_[i] - b_[i];
      for (int j = 0; j < m; ++j) v += (j <= i ? w_(i, j) : w_(j, i)) * y_[j];
      r_[i] = -v;
    }
    // (I + W D) du = r. An open term (D = 0) has a unit column, so the closed terms C solve
    // (I + W_CC D_C) du_C = r_C alone, symmetric as (I + S W_CC S) z = S r_C with S = D_C^1/2,
    // z = S du_C, by Cholesky (in s_), and the open ones follow, du_O = r_O - W_OC D_C du_C
    int nc = 0;
    for (int i = 0; i < m; ++i)
      if (d_[i] > 0.0) closed_[static_cast<size_t>(nc++)] = i;
    for (int a = 0; a < nc; ++a) {
      const int ia = closed_[static_cast<size_t>(a)];
      root_[a] = std::sqrt(d_[ia]);
      z_[a] = root_[a] * r_[ia];
      for (int c = 0; c <= a; ++c) {
        const int ic = closed_[static_cast<size_t>(c)];
        s_(a, c) = root_[a] * (ia >= ic ? w_(ia, ic) : w_(ic, ia)) * root_[c] + (a == c ? 1.0 : 0.0);
      }
    }
    FactorInPlace(nc);
    SolveCapacitance(nc, z_.data());
    for (int a = 0; a < nc; ++a) z_[a] /= root_[a];  // du_C = S^-1 z (z_a is S_a du_a: finite as S_a -> 0)
    for (int i = 0, a = 0; i < m; ++i) {
      if (a < nc && closed_[static_cast<size_t>(a)] == i) {
        ++a;
        continue;
      }
      double v = r_[i];
      for (int c = 0; c < nc; ++c) {
        const int ic = closed_[static_cast<size_t>(c)];
        v -= (i >= ic ? w_(i, ic) : w_(ic, i)) * d_[ic] * z_[c];
      }
      r_[i] = v;
    }
    for (int a = 0; a < nc; ++a) r_[closed_[static_cast<size_t>(a)]] = z_[a];
    bool converged = true;
    for (int i = 0; i < m; ++i) {
      const Term& t = terms_[static_cast<size_t>(i)];
      if (t.exponent > 0.0 && std::abs(t.beta_h2 * r_[i]) > 1e-12 + 1e-9 * std::abs(t.approach)) converged = false;
    }
    u_.head(m) += r_.head(m);
    if (converged && iterations > 0) {
      ++iterations;
      break;
    }
  }
  forces();
  contact_newton_iterations_ += iterations;
  ++contact_newton_steps_;
  contact_newton_most_ = std::max(contact_newton_most_, iterations);
}

// A_b^-1 E for the unit columns E of rows first .. first + columns - 1 (in q) into `out`
// (size x columns, by rows: a contact's few columns at one row are adjacent, which W's products
// read): through the block's band (all columns in one pass) or its own solver.
void ImexNewmarkIntegrator::SolveInfluence(Block& b, int first, int columns, double* out) {
  ++influence_updates_;
  if (!b.band.empty()) {  // all columns in one pass, by rows in place
    std::fill(out, out + static_cast<size_t>(b.size) * columns, 0.0);
    for (int p = 0; p < columns; ++p) out[static_cast<size_t>(b.Local(first + p)) * columns + p] = 1.0;
    b.band.SolveInPlace(out, columns);
    return;
  }
  for (int p = 0; p < columns; ++p) {
    b.column.setZero();
    b.column[b.Local(first + p)] = 1.0;
    b.Solve(b.column.data());
    for (int i = 0; i < b.size; ++i) out[static_cast<size_t>(i) * columns + p] = b.column[i];
  }
}

// Each block's table of influence columns: every element of the structures its contacts move on
// (located at the element's middle), if the table fits kInfluenceTableBytes; else the contacts
// keep their own columns (UpdateInfluence solves them as they enter an element).
void ImexNewmarkIntegrator::BuildInfluenceTables() {
  for (Block& b : blocks_) {
    if (b.contact_slots.empty()) continue;
    std::vector<std::pair<int, int>> elements;  // (first in q, columns)
    std::vector<int> seen;
    for (const ContactSlot& c : b.contact_slots) {
      const StructureIndex si = model_->moving_markers()[static_cast<size_t>(c.moving)].structure;
      if (std::find(seen.begin(), seen.end(), si.value()) != seen.end()) continue;
      seen.push_back(si.value());
      const Structure& st = model_->structure(si);
      const VectorX& x = st.line().x;
      for (Eigen::Index e = 0; e + 1 < x.size(); ++e) {
        LinePoint point;
        if (!st.LocateOnLine(0.5 * (x[e] + x[e + 1]), point)) continue;
        elements.emplace_back(model_->structure_offset(si) + point.first, point.columns);
      }
    }
    b.influence_table_column.assign(static_cast<size_t>(b.size), -1);
    int total = 0;
    for (const auto& [first, columns] : elements) {
      const int local = b.Local(first);
      bool inside = local >= 0;
      for (int p = 0; p < columns && inside; ++p) inside = b.Local(first + p) >= 0;
      if (!inside || b.influence_table_column[static_cast<size_t>(local)] >= 0) continue;
      b.influence_table_column[static_cast<size_t>(local)] = total;
      total += columns;
    }
    if (8.0 * static_cast<double>(b.size) * total > kInfluenceTableBytes) {
      b.influence_table_column.assign(static_cast<size_t>(b.size), -1);
      for (ContactSlot& c : b.contact_slots) c.own_influence = MatrixX::Zero(b.size, kLineMaxColumns);
      continue;
    }
    b.influence_table = MatrixX::Zero(b.size, total);
    for (const auto& [first, columns] : elements) {
      const int column = b.influence_table_column[static_cast<size_t>(b.Local(first))];
      if (column >= 0) SolveInfluence(b, first, columns, b.influence_table.col(column).data());
    }
  }
}

// A contact's influence columns A_b^-1 E on its moving element's rows (first .. first + columns - 1
// in q): from the block's table, else solved into its own.
void ImexNewmarkIntegrator::UpdateInfluence(Block& b, ContactSlot& c, int first, int columns) {
  c.influence_first = first;
  c.influence_columns = columns;
  for (int p = 0; p < columns; ++p) c.influence_rows[static_cast<size_t>(p)] = b.Local(first + p);
  const int local = b.Local(first);
  const int column = b.influence_table_column.empty() ? -1 : b.influence_table_column[static_cast<size_t>(local)];
  if (column >= 0) {
    c.influence = b.influence_table.col(column).data();
    return;
  }
  if (c.own_influence.size() == 0) c.own_influence = MatrixX::Zero(b.size, kLineMaxColumns);  // an element off the table
  SolveInfluence(b, first, columns, c.own_influence.data());
  c.influence = c.own_influence.data();
}

void ImexNewmarkIntegrator::Initialize(const State& initial) {
  x_ = initial;
  predicted_ = initial;
  t0_ = initial.time;
  steps_ = 0;
  evaluations_ = 0;
  contact_newton_iterations_ = contact_newton_steps_ = 0;
  contact_newton_most_ = 0;
  model_->CheckFinite(x_);
  ws_.skip_mass_blocks.clear();  // the initial accelerations of every coordinate, M^-1 f
  Evaluate(*model_, x_, ws_, EvaluationScope::kDynamics);
  ++evaluations_;
  CheckFiniteEvaluation(*model_, x_, ws_);
  a_ = ws_.accelerations;
  g_ = ws_.internal_state_derivatives;
  ws_.skip_mass_blocks = skip_mass_blocks_;  // the step solves the blocks' accelerations itself
}

void ImexNewmarkIntegrator::Step() {
  const double h = step(), beta = options_.beta, gamma = options_.gamma;
  State& p = predicted_;
  p.time = t0_ + static_cast<double>(steps_ + 1) * h;
  p.track_shift = x_.track_shift;
  p.q = x_.q + h * x_.v + ((0.5 - beta) * h * h) * a_;
  p.v = x_.v + ((1.0 - gamma) * h) * a_;
  p.s = x_.s + h * g_;
  Evaluate(*model_, p, ws_, EvaluationScope::kDynamics);
  ++evaluations_;
  CheckFiniteEvaluation(*model_, p, ws_);
  a_ = ws_.accelerations;  // M^-1 f~: final for the explicit coordinates
  const auto solves_start = options_.profile ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point();
  for (Block& b : blocks_) {
    if (!b.contact_slots.empty()) continue;
    // the block's right-hand side in its order, solved in place (a segment of a_ if contiguous);
    // before the contacts, which read the stiff groups' accelerations
    double* x = b.contiguous ? a_.data() + b.offset : rhs_.data();
    for (int i = 0; i < b.size; ++i) x[i] = ws_.f_total[b.coordinates[static_cast<size_t>(i)]];
    b.Couple(a_, x);
    b.Solve(x);
    if (!b.contiguous)
      for (int i = 0; i < b.size; ++i) a_[b.coordinates[static_cast<size_t>(i)]] = x[i];
  }
  if (any_contacts_) SolveContacts(beta * h * h, gamma * h);
  if (options_.profile)
    solve_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - solves_start).count();
  x_.q.noalias() = p.q + (beta * h * h) * a_;
  x_.v.noalias() = p.v + (gamma * h) * a_;
  x_.s += h * ((1.0 - gamma) * g_ + gamma * ws_.internal_state_derivatives);
  g_ = ws_.internal_state_derivatives;
  ++steps_;
  x_.time = p.time;
  model_->CheckFinite(x_, options_.divergence_limit);
}

void ImexNewmarkIntegrator::ShiftTrack(int shifts) {
  ShiftState(window_, shifts, x_, shift_scratch_);
  ShiftCoordinates(window_, shifts, a_, shift_scratch_);
  ShiftInternalStates(window_, shifts, g_, shift_scratch_);
}

StabilityLimits ImexNewmarkIntegrator::stability_limits() const {
  return LimitsOfAmplification(
      [&](double w, double c) { return ExplicitNewmarkAmplification(options_.beta, options_.gamma, w, c); });
}

std::vector<char> ImexNewmarkIntegrator::explicit_coordinates() const {
  std::vector<char> mask(static_cast<size_t>(model_->num_coordinates()), 1);
  for (const Block& b : blocks_)
    for (int c : b.coordinates) mask[static_cast<size_t>(c)] = 0;
  return mask;
}

IntegratorStatistics ImexNewmarkIntegrator::Statistics() const {
  int implicit_coordinates = 0, implicit_bodies = 0, contact_terms = 0, bandwidth = 0, groups = 0;
  for (const Block& b : blocks_) {
    groups += b.group ? 1 : 0;
    if (!b.band.empty()) bandwidth = std::max(bandwidth, b.band.bandwidth());
    implicit_coordinates += b.size;
    implicit_bodies += b.bodies;
    contact_terms += b.terms;
  }
  IntegratorStatistics statistics = {{"steps", static_cast<double>(steps_)},
          {"rhs_evaluations", static_cast<double>(evaluations_)},
          {"step_size", step()},
          {"track_shifts", static_cast<double>(track_shifts_)},
          {"beta", options_.beta},
          {"gamma", options_.gamma},
          {"implicit_track", options_.implicit_track ? 1.0 : 0.0},
          {"implicit_structures", static_cast<double>(std::count_if(blocks_.begin(), blocks_.end(),
                                                                    [](const Block& b) { return b.structures > 0; }))},
          {"implicit_bodies", static_cast<double>(implicit_bodies)},
          {"implicit_coordinates", static_cast<double>(implicit_coordinates)},
          {"implicit_contact_terms", static_cast<double>(contact_terms)},
          {"implicit_contacts", options_.implicit_contacts ? 1.0 : 0.0},
          {"implicit_contact_bodies", static_cast<double>(partners_.size())},
          {"implicit_stiff_couplings", options_.implicit_stiff_couplings ? 1.0 : 0.0},
          {"implicit_stiff_groups", static_cast<double>(groups)},
          {"sequential_blocks", options_.sequential_blocks ? 1.0 : 0.0},
          {"implicit_block_couplings", static_cast<double>(couplings_)},
          {"implicit_influence_updates", static_cast<double>(influence_updates_)},
          {"implicit_contact_newton_steps", static_cast<double>(contact_newton_steps_)},
          {"implicit_contact_newton_iterations_mean",
           contact_newton_steps_ > 0 ? static_cast<double>(contact_newton_iterations_) / static_cast<double>(contact_newton_steps_) : 0.0},
          {"implicit_contact_newton_iterations_most", static_cast<double>(contact_newton_most_)},
          {"implicit_largest_bandwidth", static_cast<double>(bandwidth)}};
  AddStageTimes(statistics);
  return statistics;
}

}  // namespace raildyn
