#include "raildyn/integrate/linear_blocks.hpp"

#include <algorithm>
#include <numeric>
#include <queue>

#include <Eigen/Cholesky>
#include <Eigen/SVD>

namespace raildyn {

namespace {

using Sparse = LinearBlock::Sparse;
using Triplets = std::vector<Eigen::Triplet<double>>;

// Owners of coordinates as nodes of the coupling graph: bodies 0..B-1, structures B..B+S-1
// (-1: the ground).
int Owner(const Model& m, const Marker& mk) {
  if (mk.body.is_valid()) return mk.body.value();
  if (mk.structure.is_valid()) return static_cast<int>(m.bodies().size()) + mk.structure.value();
  return -1;
}

struct Graph {
  std::vector<char> dynamic;             // per body: a non-assembled element acts on it
  std::vector<std::vector<int>> links;   // per owner: owners joined to it by an assembled element
};

Graph Couplings(const Model& m) {
  const int nb = static_cast<int>(m.bodies().size()), ns = static_cast<int>(m.structures().size());
  const AssembledLinearForces& lf = m.linear_forces();
  Graph g;
  g.dynamic.assign(static_cast<size_t>(nb), 0);
  g.links.resize(static_cast<size_t>(nb + ns));
  for (size_t e = 0; e < m.force_elements().size(); ++e) {
    std::vector<int> owners;
    for (MarkerIndex mi : m.force_elements()[e]->markers()) {
      const int o = Owner(m, m.marker(mi));
      if (o >= 0) owners.push_back(o);
    }
    if (!lf.assembled[e]) {
      for (int o : owners)
        if (o < nb) g.dynamic[static_cast<size_t>(o)] = 1;
      continue;
    }
    for (int a : owners)
      for (int b : owners)
        if (a != b) g.links[static_cast<size_t>(a)].push_back(b);
  }
  return g;
}

// Per owner: 1 for the linear track (every structure and the track bodies).
std::vector<char> TrackOwners(const Model& m, const Graph& g) {
  const int nb = static_cast<int>(m.bodies().size()), ns = static_cast<int>(m.structures().size());
  std::vector<char> track(static_cast<size_t>(nb + ns), 0);
  std::queue<int> open;
  for (int s = 0; s < ns; ++s) open.push(nb + s);
  while (!open.empty()) {
    const int o = open.front();
    open.pop();
    if (track[static_cast<size_t>(o)]) continue;
    track[static_cast<size_t>(o)] = 1;
    for (int p : g.links[static_cast<size_t>(o)])
      if (!track[static_cast<size_t>(p)] && (p >= nb || !g.dynamic[static_cast<size_t>(p)])) open.push(p);
  }
  return track;
}

struct OwnerInfo {
  std::string name;
  int offset = 0, size = 0;
  bool structure = false;
};

OwnerInfo Info(const Model& m, int o) {
  const int nb = static_cast<int>(m.bodies().size());
  if (o < nb) {
    const Body& b = m.bodies()[static_cast<size_t>(o)];
    return {b.name(), m.body_offset(BodyIndex(o)), b.num_dofs(), false};
  }
  const StructureIndex s(o - nb);
  return {m.structure(s).name(), m.structure_offset(s), m.structure(s).num_dofs(), true};
}

// The x position of each coordinate of an owner: a structure's by the node it moves, a body's
// by its centre of gravity.
void Positions(const Model& m, int o, std::vector<double>& x) {
  const OwnerInfo info = Info(m, o);
  if (!info.structure) {
    const double p = m.bodies()[static_cast<size_t>(o)].position().x();
    for (int i = 0; i < info.size; ++i) x[static_cast<size_t>(info.offset + i)] = p;
    return;
  }
  const Structure& s = m.structure(StructureIndex(o - static_cast<int>(m.bodies().size())));
  for (const StructureNode& node : s.nodes())
    for (int c : node.coordinates)
      if (c >= 0) x[static_cast<size_t>(info.offset + c)] = node.position.x();
}

// M, K, C of the linear forces among `coordinates` (block order), from every linear source.
void Assemble(const Model& m, const std::vector<int>& owners, bool elements, LinearBlock& b) {
  const int n = m.num_coordinates();
  std::vector<int> local(static_cast<size_t>(n), -1);
  for (int i = 0; i < b.size(); ++i) local[static_cast<size_t>(b.coordinates[static_cast<size_t>(i)])] = i;
  auto at = [&](int global) { return local[static_cast<size_t>(global)]; };
  Triplets tm, tk, tc;
  const int nb = static_cast<int>(m.bodies().size());
  for (int o : owners) {
    const OwnerInfo info = Info(m, o);
    if (info.structure) {
      const Structure& s = m.structure(StructureIndex(o - nb));
      for (const auto* pair : {&s.mass_matrix(), &s.stiffness(), &s.damping()}) {
        Triplets& t = pair == &s.mass_matrix() ? tm : pair == &s.stiffness() ? tk : tc;
        for (int c = 0; c < pair->outerSize(); ++c)
          for (Structure::Sparse::InnerIterator it(*pair, c); it; ++it)
            t.emplace_back(at(info.offset + static_cast<int>(it.row())), at(info.offset + c), it.value());
      }
      continue;
    }
    const MatrixX mass = m.bodies()[static_cast<size_t>(o)].MassMatrix();
    for (int c = 0; c < info.size; ++c)
      for (int r = 0; r < info.size; ++r)
        if (mass(r, c) != 0.0) tm.emplace_back(at(info.offset + r), at(info.offset + c), mass(r, c));
  }
  for (const ModalCoordinates& mc : m.modal_coordinates())
    for (int k = 0; k < mc.stiffness.size(); ++k) {
      const int i = at(mc.offset + k);
      if (i < 0) continue;
      tk.emplace_back(i, i, mc.stiffness[k]);
      tc.emplace_back(i, i, mc.damping[k]);
    }
  if (elements) {
    const AssembledLinearForces& lf = m.linear_forces();
    for (const AssembledLinearForces::BodyBlock& bb : lf.body_blocks) {
      if (at(bb.offset) < 0) continue;
      for (int c = 0; c < bb.stiffness.cols(); ++c)
        for (int r = 0; r < bb.stiffness.rows(); ++r) {
          if (bb.stiffness(r, c) != 0.0) tk.emplace_back(at(bb.offset + r), at(bb.offset + c), bb.stiffness(r, c));
          if (bb.damping(r, c) != 0.0) tc.emplace_back(at(bb.offset + r), at(bb.offset + c), bb.damping(r, c));
        }
    }
    for (const auto* a : {&lf.stiffness, &lf.damping}) {
      Triplets& t = a == &lf.stiffness ? tk : tc;
      for (int global : b.coordinates)
        for (AssembledLinearForces::RowSparse::InnerIterator it(*a, global); it; ++it) {
          const int c = at(static_cast<int>(it.col()));
          if (c >= 0) t.emplace_back(at(global), c, it.value());
        }
    }
  }
  const int size = b.size();
  b.mass.resize(size, size);
  b.mass.setFromTriplets(tm.begin(), tm.end());
  b.stiffness.resize(size, size);
  b.stiffness.setFromTriplets(tk.begin(), tk.end());
  b.damping.resize(size, size);
  b.damping.setFromTriplets(tc.begin(), tc.end());
}

}  // namespace

bool LinearBlock::contiguous() const {
  for (size_t i = 1; i < coordinates.size(); ++i)
    if (coordinates[i] != coordinates[i - 1] + 1) return false;
  return true;
}

std::vector<LinearBlock> LinearTrackBlocks(const Model& m, bool track) {
  const int nb = static_cast<int>(m.bodies().size()), ns = static_cast<int>(m.structures().size());
  const Graph g = Couplings(m);
  std::vector<char> member(static_cast<size_t>(nb + ns), 0);
  for (int s = 0; s < ns; ++s) member[static_cast<size_t>(nb + s)] = 1;
  if (track) member = TrackOwners(m, g);
  // coupled components: structures and small track bodies joined by linear elements; a larger
  // track body alone
  auto coupled = [&](int o) { return o >= nb || Info(m, o).size <= kCoupledBodyLimit; };
  std::vector<int> component(static_cast<size_t>(nb + ns), -1);
  int count = 0;
  for (int start = 0; start < nb + ns; ++start) {
    if (!member[static_cast<size_t>(start)] || component[static_cast<size_t>(start)] >= 0) continue;
    std::queue<int> open;
    open.push(start);
    component[static_cast<size_t>(start)] = count;
    while (!open.empty() && track && coupled(start)) {
      const int o = open.front();
      open.pop();
      for (int p : g.links[static_cast<size_t>(o)])
        if (member[static_cast<size_t>(p)] && coupled(p) && component[static_cast<size_t>(p)] < 0) {
          component[static_cast<size_t>(p)] = count;
          open.push(p);
        }
    }
    ++count;
  }
  std::vector<double> x(static_cast<size_t>(m.num_coordinates()), 0.0);
  std::vector<LinearBlock> blocks(static_cast<size_t>(count));
  std::vector<std::vector<int>> owners(static_cast<size_t>(count));
  for (int o = 0; o < nb + ns; ++o) {
    const int c = component[static_cast<size_t>(o)];
    if (c < 0) continue;
    const OwnerInfo info = Info(m, o);
    LinearBlock& b = blocks[static_cast<size_t>(c)];
    if (info.structure || b.name.empty()) b.name += (b.name.empty() ? "" : " + ") + info.name;
    (info.structure ? b.structures : b.bodies) += 1;
    for (int i = 0; i < info.size; ++i) b.coordinates.push_back(info.offset + i);
    owners[static_cast<size_t>(c)].push_back(o);
    Positions(m, o, x);
  }
  for (size_t c = 0; c < blocks.size(); ++c) {
    LinearBlock& b = blocks[c];
    if (b.structures > 0 && b.bodies > 0) b.name += " with " + std::to_string(b.bodies) + " track bodies";
    if (owners[c].size() > 1)  // along the track: banded
      std::stable_sort(b.coordinates.begin(), b.coordinates.end(),
                       [&](int i, int j) { return x[static_cast<size_t>(i)] < x[static_cast<size_t>(j)]; });
    Assemble(m, owners[c], track, b);
  }
  std::sort(blocks.begin(), blocks.end(), [](const LinearBlock& a, const LinearBlock& b) {
    return *std::min_element(a.coordinates.begin(), a.coordinates.end()) <
           *std::min_element(b.coordinates.begin(), b.coordinates.end());
  });
  return blocks;
}

std::vector<LinearBlock> StiffBodyGroups(const Model& m, double h, double beta, double gamma,
                                         const std::vector<char>& track_coordinates, int max_size) {
  const int nb = static_cast<int>(m.bodies().size());
  std::vector<int> body_of(static_cast<size_t>(m.num_coordinates()), -1);  // explicit bodies' coordinates
  std::vector<Eigen::LLT<MatrixX>> mass(static_cast<size_t>(nb));
  for (int o = 0; o < nb; ++o) {
    const OwnerInfo info = Info(m, o);
    bool track = false;
    for (int i = info.offset; i < info.offset + info.size; ++i) track = track || track_coordinates[static_cast<size_t>(i)];
    if (track || info.size == 0 || info.size > max_size) continue;
    mass[static_cast<size_t>(o)].compute(m.bodies()[static_cast<size_t>(o)].MassMatrix());
    if (mass[static_cast<size_t>(o)].info() != Eigen::Success) continue;
    for (int i = info.offset; i < info.offset + info.size; ++i) body_of[static_cast<size_t>(i)] = o;
  }
  // beta h^2 K_ij + gamma h C_ij per pair (i < j) with a constant linear coupling, and each body's
  // own block (i = j)
  std::vector<std::pair<std::pair<int, int>, MatrixX>> pairs;
  std::vector<MatrixX> own(static_cast<size_t>(nb));
  for (int o = 0; o < nb; ++o)
    if (Info(m, o).size > 0 && body_of[static_cast<size_t>(Info(m, o).offset)] == o) own[static_cast<size_t>(o)] = MatrixX::Zero(Info(m, o).size, Info(m, o).size);
  const ConstantJacobian& jac = m.constant_jacobian();
  for (const auto* matrix : {&jac.stiffness, &jac.damping}) {
    const double factor = matrix == &jac.stiffness ? beta * h * h : gamma * h;
    for (int c = 0; c < matrix->outerSize(); ++c) {
      const int j = body_of[static_cast<size_t>(c)];
      if (j < 0) continue;
      for (Eigen::SparseMatrix<double, Eigen::ColMajor, int>::InnerIterator it(*matrix, c); it; ++it) {
        const int i = body_of[static_cast<size_t>(it.row())];
        if (i < 0 || i > j || it.value() == 0.0) continue;
        if (i == j) {
          own[static_cast<size_t>(j)](static_cast<int>(it.row()) - m.body_offset(BodyIndex(j)), c - m.body_offset(BodyIndex(j))) +=
              factor * it.value();
          continue;
        }
        auto found = std::find_if(pairs.begin(), pairs.end(), [&](const auto& p) { return p.first == std::make_pair(i, j); });
        if (found == pairs.end()) {
          pairs.push_back({{i, j}, MatrixX::Zero(Info(m, i).size, Info(m, j).size)});
          found = pairs.end() - 1;
        }
        found->second(static_cast<int>(it.row()) - m.body_offset(BodyIndex(i)), c - m.body_offset(BodyIndex(j))) +=
            factor * it.value();
      }
    }
  }
  // || L_i^-1 t L_j^-T ||_2, M_i = L_i L_i^T
  const auto scaled_norm = [&](int i, int j, const MatrixX& t) {
    const MatrixX li = mass[static_cast<size_t>(i)].matrixL().solve(t);
    const MatrixX scaled = mass[static_cast<size_t>(j)].matrixL().solve(li.transpose()).transpose();
    return Eigen::JacobiSVD<MatrixX>(scaled).singularValues()(0);
  };
  std::vector<std::pair<double, std::pair<int, int>>> stiff;  // (lambda, pair), stiffest first
  for (const auto& [ij, t] : pairs) {
    const double lambda = scaled_norm(ij.first, ij.second, t);
    if (lambda > kStiffCoupling) stiff.push_back({lambda, ij});
  }
  std::sort(stiff.begin(), stiff.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<int> root(static_cast<size_t>(nb)), size(static_cast<size_t>(nb), 0);
  std::iota(root.begin(), root.end(), 0);
  for (int o = 0; o < nb; ++o) size[static_cast<size_t>(o)] = Info(m, o).size;
  const auto find = [&](int o) {
    while (root[static_cast<size_t>(o)] != o) o = root[static_cast<size_t>(o)] = root[static_cast<size_t>(root[static_cast<size_t>(o)])];
    return o;
  };
  for (const auto& [lambda, ij] : stiff) {
    const int a = find(ij.first), b = find(ij.second);
    if (a == b || size[static_cast<size_t>(a)] + size[static_cast<size_t>(b)] > max_size) continue;
    root[static_cast<size_t>(b)] = a;
    size[static_cast<size_t>(a)] += size[static_cast<size_t>(b)];
  }
  // a body stiff on its own, mu_i = max eig L_i^-1 (beta h^2 K_ii + gamma h C_ii) L_i^-T > kStiffSelf
  // (a light body on a stiff spring to the ground or to a heavy body: the coupling's lambda_ij is
  // small, its own explicit omega h is not), is a group even alone
  std::vector<char> stiff_alone(static_cast<size_t>(nb), 0);
  for (int o = 0; o < nb; ++o) {
    if (own[static_cast<size_t>(o)].size() == 0) continue;
    const MatrixX& t = own[static_cast<size_t>(o)];
    stiff_alone[static_cast<size_t>(o)] = scaled_norm(o, o, t) > kStiffSelf ? 1 : 0;
  }
  std::vector<LinearBlock> groups;
  std::vector<int> group_of(static_cast<size_t>(nb), -1);
  std::vector<std::vector<int>> owners;
  for (int o = 0; o < nb; ++o) {
    const int r = find(o);
    if (r == o && size[static_cast<size_t>(o)] == Info(m, o).size && !stiff_alone[static_cast<size_t>(o)]) continue;
    if (group_of[static_cast<size_t>(r)] < 0) {
      group_of[static_cast<size_t>(r)] = static_cast<int>(groups.size());
      groups.emplace_back();
      owners.emplace_back();
    }
    LinearBlock& b = groups[static_cast<size_t>(group_of[static_cast<size_t>(r)])];
    const OwnerInfo info = Info(m, o);
    if (b.name.empty()) b.name = info.name;
    b.bodies += 1;
    for (int i = 0; i < info.size; ++i) b.coordinates.push_back(info.offset + i);
    owners[static_cast<size_t>(group_of[static_cast<size_t>(r)])].push_back(o);
  }
  for (size_t g = 0; g < groups.size(); ++g) {
    groups[g].name += groups[g].bodies > 1 ? " with " + std::to_string(groups[g].bodies - 1) + " bodies on stiff couplings"
                                           : " (stiff on its own)";
    Assemble(m, owners[g], true, groups[g]);
  }
  return groups;
}

}  // namespace raildyn
