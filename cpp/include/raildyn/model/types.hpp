#pragma once
/// @file
/// Notation used throughout raildyn.
///
/// Axes (as in the seeds): x along the track in the direction of travel, y lateral to the right,
/// z vertical downward; roll, pitch, yaw about x, y, z (right-hand rule). SI units.
///
/// Kinematics are small-displacement about a reference configuration that moves with the track
/// (the formulation of Zhai's vehicle-track models and of GENSYS's linearised kinematics): the
/// displacement of a marker is linear in its body's coordinates, u_P = J_P q_B, with J_P constant.
/// A "motion" 6-vector is (dx, dy, dz, droll, dpitch, dyaw); a "wrench" 6-vector is
/// (Fx, Fy, Fz, Mx, My, Mz), both expressed along the track axes.
#include <Eigen/Core>

namespace raildyn {

using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix3 = Eigen::Matrix3d;
using Matrix6 = Eigen::Matrix<double, 6, 6>;
using VectorX = Eigen::VectorXd;
using MatrixX = Eigen::MatrixXd;

/// Displacement and velocity of a marker (6-vectors, see above).
struct MarkerKinematics {
  Vector6 displacement = Vector6::Zero();
  Vector6 velocity = Vector6::Zero();
};

}  // namespace raildyn
