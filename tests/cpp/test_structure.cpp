// Structure components (body/structure.hpp): a finite-element structure must behave exactly as the
// same system built from bodies and springs, and its input is validated.
#include <gtest/gtest.h>

#include <cmath>

#include "raildyn/force/constant_force.hpp"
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

// A beam line in the 3D layout (stride 5: w, psi, v, theta, phi per node) over three unequal
// elements, with different vertical and lateral shear parameters (cpp body/structure.hpp).
Structure Line3D(const Eigen::Vector3d& phi, const Eigen::Vector3d& phi_lateral) {
  const int nodes = 4, n = 5 * nodes;
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.push_back("q" + std::to_string(i));
  BeamLine line;
  line.x = Eigen::Vector4d(-0.3, 0.1, 0.35, 1.0);
  line.phi = phi;
  line.phi_lateral = phi_lateral;
  line.stride = 5;
  return Structure("rail", names, VectorX::Ones(n), Sparse(n, n), Sparse(n, n), {}, line);
}

// Node-wise values of a field: w, psi, v, theta, phi at every node from functions of x.
template <class W, class Psi, class V, class Theta, class Phi>
VectorX Field(const Structure& s, W w, Psi psi, V v, Theta theta, Phi phi) {
  VectorX q(s.num_dofs());
  for (Eigen::Index i = 0; i < s.line().x.size(); ++i) {
    const double x = s.line().x[i];
    q.segment<5>(5 * i) << w(x), psi(x), v(x), theta(x), phi(x);
  }
  return q;
}

Vector6 Motion(const Structure& s, const VectorX& q, double x) {
  LinePoint p;
  EXPECT_TRUE(s.LocateOnLine(x, p)) << x;
  EXPECT_EQ(p.columns, 10);
  Eigen::Matrix<double, 10, 1> qe = q.segment<10>(p.first);
  return p.jacobian * qe;
}

// Reference: a rigid-body motion (translation and small rotation) of the beam is reproduced
// exactly by the interpolation, for any shear parameters (Friedman and Kosmatka 1993: the
// shape functions contain the rigid modes). Tolerance 1e-14 (round-off).
TEST(BeamLine, Stride5ReproducesRigidMotion) {
  const Structure s = Line3D({0.3, 0.1, 0.7}, {0.05, 0.02, 0.4});
  // translation (0, b, a) and rotation (roll c, pitch r, yaw t) about the origin, z down:
  // z = a - r x (pitch about +y lowers +x... w = -r x), y = b + t x (yaw about +z carries +x to +y)
  const double a = 1e-3, b = -2e-3, c = 3e-3, r = 4e-3, t = -5e-3;
  const VectorX q = Field(
      s, [&](double x) { return a - r * x; }, [&](double) { return -r; }, [&](double x) { return b + t * x; },
      [&](double) { return t; }, [&](double) { return c; });
  for (double x : {-0.3, -0.12, 0.1, 0.2, 0.349, 0.77, 1.0}) {
    const Vector6 u = Motion(s, q, x);
    EXPECT_NEAR(u[0], 0.0, 1e-14);
    EXPECT_NEAR(u[1], b + t * x, 1e-14) << x;
    EXPECT_NEAR(u[2], a - r * x, 1e-14) << x;
    EXPECT_NEAR(u[3], c, 1e-14) << x;
    EXPECT_NEAR(u[4], r, 1e-14) << x;
    EXPECT_NEAR(u[5], t, 1e-14) << x;
  }
}

// Reference: at a node the interpolation is the node's own coordinates (with the marker signs:
// pitch = -psi, yaw = +theta). Tolerance 1e-15.
TEST(BeamLine, Stride5GivesNodalValuesAtTheNode) {
  const Structure s = Line3D({0.3, 0.1, 0.7}, {0.05, 0.02, 0.4});
  VectorX q(s.num_dofs());
  for (int i = 0; i < q.size(); ++i) q[i] = 1e-3 * std::sin(1.0 + 2.3 * i);
  for (int node : {0, 1, 2, 3}) {
    const Vector6 u = Motion(s, q, s.line().x[node]);
    const auto n = q.segment<5>(5 * node);
    EXPECT_NEAR(u[1], n[2], 1e-15) << node;   // y = v
    EXPECT_NEAR(u[2], n[0], 1e-15) << node;   // z = w
    EXPECT_NEAR(u[3], n[4], 1e-15) << node;   // roll = phi
    EXPECT_NEAR(u[4], -n[1], 1e-15) << node;  // pitch = -psi
    EXPECT_NEAR(u[5], n[3], 1e-15) << node;   // yaw = +theta
  }
}

// Reference: the stored x-derivative of the Jacobian equals a central difference of the position
// inside an element (tolerance 1e-7 relative, O(h^2) with h = 1e-5 m); and in the Euler-Bernoulli
// limit (shear parameters 0) the yaw equals dy/dx and the pitch -dz/dx, which is the right-hand
// rule for x forward, y right, z down (tolerance 1e-9 relative to the slope).
TEST(BeamLine, Stride5SlopeMatchesFiniteDifference) {
  for (const double shear : {0.0, 1.0}) {
    const Structure s = Line3D(shear * Eigen::Vector3d(0.3, 0.1, 0.7), shear * Eigen::Vector3d(0.05, 0.02, 0.4));
    const VectorX q = Field(
        s, [](double x) { return 1e-3 * std::sin(2 * x); }, [](double x) { return 2e-3 * std::cos(2 * x); },
        [](double x) { return 1e-3 * std::cos(3 * x); }, [](double x) { return -3e-3 * std::sin(3 * x); },
        [](double x) { return 1e-3 * x * x; });
    const double h = 1e-5;
    for (double x : {-0.2, 0.0, 0.2, 0.3, 0.6, 0.9}) {
      LinePoint p;
      ASSERT_TRUE(s.LocateOnLine(x, p));
      const Eigen::Matrix<double, 10, 1> qe = q.segment<10>(p.first);
      const Vector6 slope = p.slope * qe;
      const Vector6 fd = (Motion(s, q, x + h) - Motion(s, q, x - h)) / (2 * h);
      for (int r = 1; r < 6; ++r) EXPECT_NEAR(slope[r], fd[r], 1e-7 * slope.norm() + 1e-13) << x << " row " << r;
      const Vector6 u = Motion(s, q, x);
      if (shear == 0.0) {
        EXPECT_NEAR(u[5], slope[1], 1e-9 * slope.norm()) << "yaw = dy/dx at " << x;
        EXPECT_NEAR(u[4], -slope[2], 1e-9 * slope.norm()) << "pitch = -dz/dx at " << x;
      }
    }
  }
}

// The lateral plane has its own shear parameter: with shear only laterally, the vertical rows
// keep the Euler-Bernoulli relation pitch = -dz/dx while the lateral ones do not (yaw != dy/dx).
TEST(BeamLine, Stride5UsesTheLateralShearParameter) {
  const Structure s = Line3D(Eigen::Vector3d::Zero(), Eigen::Vector3d(2.0, 2.0, 2.0));
  const VectorX q = Field(
      s, [](double x) { return 1e-3 * x * x * x; }, [](double x) { return 3e-3 * x * x; },
      [](double x) { return 1e-3 * x * x * x; }, [](double x) { return 3e-3 * x * x; }, [](double) { return 0.0; });
  // a cubic with rotations = slope at the nodes: the interpolation satisfies the homogeneous
  // Timoshenko equations, psi - dw/dx = (E I / kappa G A) d3w/dx3, not 0 for a cubic with shear
  LinePoint p;
  ASSERT_TRUE(s.LocateOnLine(0.22, p));
  const Eigen::Matrix<double, 10, 1> qe = q.segment<10>(p.first);
  const Vector6 u = p.jacobian * qe, slope = p.slope * qe;
  EXPECT_NEAR(u[4], -slope[2], 1e-12);
  EXPECT_GT(std::abs(u[5] - slope[1]), 1e-6);
}

TEST(BeamLine, RejectsInconsistentLayout) {
  const int n = 10;
  std::vector<std::string> names(n, "q");
  for (int i = 0; i < n; ++i) names[static_cast<size_t>(i)] += std::to_string(i);
  BeamLine line;
  line.x = Eigen::Vector2d(0.0, 1.0);
  line.phi = Eigen::VectorXd::Constant(1, 0.1);
  line.stride = 5;  // without lateral shear parameters
  try {
    Structure("rail", names, VectorX::Ones(n), Sparse(n, n), Sparse(n, n), {}, line);
    FAIL() << "stride 5 without phi_lateral accepted";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("phi_lateral"), std::string::npos) << e.what();
  }
  line.stride = 3;
  line.phi_lateral = Eigen::VectorXd::Constant(1, 0.1);
  EXPECT_THROW(Structure("rail", names, VectorX::Ones(n), Sparse(n, n), Sparse(n, n), {}, line), ModelError);
  line.stride = 5;
  Structure ok("rail", names, VectorX::Ones(n), Sparse(n, n), Sparse(n, n), {}, line);
  EXPECT_EQ(ok.line().stride, 5);
  EXPECT_THROW(Structure("rail", {"a", "b", "c", "d", "e", "f", "g", "h", "i"}, VectorX::Ones(9), Sparse(9, 9),
                         Sparse(9, 9), {}, line),
               ModelError);  // 2 nodes x 5 coordinates do not fit in 9
}

// Reference: virtual work. A force on a moving marker of a 3D beam line is distributed as
// J^T w on the element's ten coordinates, so f . dq = w . (J dq) for any dq (tolerance 1e-12
// relative); the marker's displacement is J q.
TEST(BeamLine, MovingMarkerOnStride5LineDistributesItsLoad) {
  ModelBuilder b(0.0);
  const StructureIndex s = b.AddStructure(Line3D({0.3, 0.1, 0.7}, {0.05, 0.02, 0.4}));
  const MarkerIndex m = b.AddMovingMarker("wheel", s, 0.2, 0.0);
  Vector6 load;
  load << 0.0, 2e4, 1e5, 3e3, -4e3, 5e3;
  b.AddForceElement(std::make_shared<ConstantForce>("load", m, load));
  const auto model = b.Finalize();
  State x = model->MakeState();
  for (int i = 0; i < x.q.size(); ++i) x.q[i] = 1e-3 * std::cos(0.5 + 1.7 * i);
  Workspace ws = model->MakeWorkspace();
  Evaluate(*model, x, ws);
  LinePoint p;
  ASSERT_TRUE(model->structure(s).LocateOnLine(0.2, p));
  EXPECT_EQ(ws.moving_columns[0], 10);
  EXPECT_EQ(ws.moving_first[0], 5);  // element 1 starts at node 1
  const Eigen::Matrix<double, 10, 1> qe = x.q.segment<10>(p.first);
  const Vector6 u = ws.marker_kinematics[static_cast<size_t>(m.value())].displacement;
  EXPECT_NEAR((u - p.jacobian * qe).norm(), 0.0, 1e-15);
  VectorX dq = VectorX::Zero(x.q.size());
  dq.segment<10>(p.first).setLinSpaced(10, -1.0, 2.0);
  const Eigen::Matrix<double, 10, 1> dqe = dq.segment<10>(p.first);
  const double work = load.dot(p.jacobian * dqe);
  EXPECT_NEAR(ws.f_elements.dot(dq), work, 1e-12 * std::abs(work));
  // outside the element nothing is loaded
  EXPECT_EQ(ws.f_elements.head(5).norm(), 0.0);
  EXPECT_EQ(ws.f_elements.tail(5).norm(), 0.0);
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
