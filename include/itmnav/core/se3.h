// Rigid transforms with uncertainty: the SE(3) exponential and logarithm, adjoints, and
// composition and inversion of poses with 6x6 covariances.
//
// Tangent ordering: xi = (rho, phi) = (x, y, z, rx, ry, rz): translation first, then rotation
// (an axis-angle vector), metres and radians. Every 6-vector and 6x6 matrix in itmnav uses it.
//
// Convention: right (body-frame) perturbations. A pose with covariance S stands for the random
// pose T = T_mean * exp(xi), xi ~ N(0, S): the noise lives in the frame the pose maps from (the
// body or sensor frame), as in GTSAM's "local" coordinates. Under it, to first order,
//   compose:  T1 * T2      has  S = Ad(T2^-1) S1 Ad(T2^-1)^T + S2   (T1, T2 independent)
//   inverse:  T^-1         has  S' = Ad(T) S Ad(T)^T
// where Ad(T) = [[R, [t]x R], [0, R]] in this ordering, so that T exp(xi) T^-1 = exp(Ad(T) xi).
#pragma once

#include <Eigen/Core>

#include "itmnav/core/types.h"

namespace itmnav {

using Tangent6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

/// [v]x: the skew-symmetric matrix with [v]x w = v x w.
Eigen::Matrix3d skew(const Vector& v);

/// SO(3) exponential (Rodrigues) and logarithm (angle in [0, pi]).
Eigen::Matrix3d so3Exp(const Vector& phi);
Vector so3Log(const Eigen::Matrix3d& rotation);

/// SE(3) exponential and logarithm; se3Log(se3Exp(xi)) == xi for rotation angles below pi.
Pose se3Exp(const Tangent6& xi);
Tangent6 se3Log(const Pose& pose);

/// Ad(T): T exp(xi) T^-1 = exp(Ad(T) xi).
Matrix6 adjoint(const Pose& pose);

struct PoseWithCovariance {
  Pose pose = Pose::Identity();
  Matrix6 covariance = Matrix6::Zero();  ///< right perturbation, (translation, rotation) order
};

/// a * b, a and b independent.
PoseWithCovariance compose(const PoseWithCovariance& a, const PoseWithCovariance& b);
/// a^-1.
PoseWithCovariance inverse(const PoseWithCovariance& a);
/// a^-1 * b (the pose of b in a's frame), a and b independent.
PoseWithCovariance between(const PoseWithCovariance& a, const PoseWithCovariance& b);

/// A pose from metres and Z-Y-X yaw/pitch/roll in radians, with a diagonal covariance.
PoseWithCovariance withDiagonalCovariance(const Pose& pose, const Tangent6& variances);

/// xi^T S^-1 xi for the error xi = log(mean^-1 * truth): the normalised estimation error
/// squared; its expectation is 6 when S is right. S must be positive definite.
double normalisedErrorSquared(const PoseWithCovariance& estimate, const Pose& truth);

}  // namespace itmnav
