// Structure components (body/structure.hpp): a finite-element structure must behave exactly as the
// same system built from bodies and springs, and its input is validated.
#include <gtest/gtest.h>

#include "raildyn/integrate/track_window.hpp"
#include "raildyn/io/sensor.hpp"
#include "raildyn/model/errors.hpp"
#include "raildyn/model/evaluate.hpp"
#include "raildyn/model/jacobian.hpp"
#include "sample_models.hpp"

namespace raildyn {
namespace {

using Sparse = Structure::Sparse;

Sparse ChainStiffness(int n, double k) {  // fixed-free chain: k tridiag(-1, 2, -1), last diagonal k
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, i + 1 < n ? 2 * k : k);
    if (i + 1 < n) {
      t.emplace_back(i, i + 1, -k);
      t.emplace_back(i + 1, i, -k);
    }
  }
  Sparse m(n, n);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

std::shared_ptr<const Model> ChainStructure(int n, double mass, double k, double g) {
  ModelBuilder b(g);
  std::vector<StructureNode> nodes;
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) {
    StructureNode node;
    node.name = "n" + std::to_string(i);
    node.coordinates[2] = i;  // z
    nodes.push_back(node);
    names.push_back("z[" + std::to_string(i) + "]");
  }
  b.AddStructure(Structure("chain", names, VectorX::Constant(n, mass), ChainStiffness(n, k), Sparse(n, n), nodes));
  return b.Finalize();
}

// Reference: the sample chain of bodies and springs (closed-form stiffness in test_model).
TEST(Structure, MatchesTheSameChainOfBodies) {
  const int n = 5;
  const auto structure = ChainStructure(n, 2.0, 300.0, 9.81);
  samples::ChainParams p;
  p.masses = n;
  p.mass = 2.0;
  p.stiffness = 300.0;
  p.gravity = 9.81;
  const auto bodies = samples::Chain(p);
  State a = structure->MakeState(), b = bodies->MakeState();
  for (int i = 0; i < n; ++i) a.q[i] = b.q[i] = 0.01 * (i + 1) * (i % 2 ? -1 : 1);
  Workspace wa = structure->MakeWorkspace(), wb = bodies->MakeWorkspace();
  Evaluate(*structure, a, wa);
  Evaluate(*bodies, b, wb);
  for (int i = 0; i < n; ++i) EXPECT_NEAR(wa.accelerations[i], wb.accelerations[i], 1e-12) << i;
  EXPECT_NEAR(CalcPotentialEnergy(*structure, a, wa), CalcPotentialEnergy(*bodies, b, wb), 1e-12);
  const SystemJacobian ja = CalcSystemJacobian(*structure, a, wa);
  const SystemJacobian jb = CalcSystemJacobian(*bodies, b, wb);
  EXPECT_NEAR((MatrixX(ja.K) - MatrixX(jb.K)).norm(), 0.0, 1e-6);
}

TEST(Structure, NodeMarkerMapsMotionsWithSigns) {
  ModelBuilder b(0.0);
  StructureNode node;
  node.name = "n0";
  node.coordinates[2] = 0;  // z = w
  node.coordinates[4] = 1;  // pitch = -psi
  node.signs[4] = -1.0;
  Sparse k(2, 2);
  k.insert(0, 0) = 1.0;
  k.insert(1, 1) = 1.0;
  const StructureIndex s = b.AddStructure(Structure("rail", {"w", "psi"}, Eigen::Vector2d(1.0, 1.0), k, Sparse(2, 2), {node}));
  const MarkerIndex m = b.AddStructureNodeMarker("p", s, "n0");
  const auto model = b.Finalize();
  State x = model->MakeState();
  x.q << 0.002, 0.03;
  Workspace ws = model->MakeWorkspace();
  CalcMarkerKinematics(*model, x, ws);
  const Vector6 u = ws.marker_kinematics[static_cast<size_t>(m.value())].displacement;
  EXPECT_DOUBLE_EQ(u[2], 0.002);
  EXPECT_DOUBLE_EQ(u[4], -0.03);
  EXPECT_EQ(ResolveSensor(*model, {"w", "coordinate", "rail.w", ""}).unit, "m");
  EXPECT_EQ(ResolveSensor(*model, {"psi", "coordinate", "rail.psi", ""}).unit, "rad");
}

TEST(Structure, RejectsBadInput) {
  Sparse nonsym(2, 2);
  nonsym.insert(0, 1) = 1.0;
  try {
    Structure("slab", {"a", "b"}, Eigen::Vector2d(1.0, 1.0), nonsym, Sparse(2, 2), {});
    FAIL() << "non-symmetric stiffness accepted";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("slab"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("non-symmetric"), std::string::npos);
  }
  EXPECT_THROW(Structure("slab", {"a", "b"}, Eigen::Vector2d(1.0, 0.0), Sparse(2, 2), Sparse(2, 2), {}), ModelError);
  EXPECT_THROW(Structure("slab", {"a"}, Eigen::Vector2d(1.0, 1.0), Sparse(2, 2), Sparse(2, 2), {}), ModelError);
}

}  // namespace
}  // namespace raildyn

namespace raildyn {
namespace {

// Track window relabelling (integrate/track_window.hpp): each coordinate takes the value of its
// `from` coordinate once per shift, and the track shift grows by one period per shift.
TEST(TrackWindow, ShiftRelabelsStateAndCountsPeriods) {
  TrackWindow w;
  w.period = 0.6;
  w.from = {1, 2, 2, 3};  // a chain of 3 moving one place; the front (2) keeps its value; 3 outside
  State s;
  s.q = Eigen::Vector4d(10, 20, 30, 40);
  s.v = Eigen::Vector4d(1, 2, 3, 4);
  s.s = VectorX();
  VectorX scratch;
  ShiftState(w, 2, s, scratch);
  EXPECT_EQ(s.q, Eigen::Vector4d(30, 30, 30, 40));
  EXPECT_EQ(s.v, Eigen::Vector4d(3, 3, 3, 4));
  EXPECT_DOUBLE_EQ(s.track_shift, 1.2);
}

}  // namespace
}  // namespace raildyn
