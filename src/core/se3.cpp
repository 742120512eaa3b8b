#include "itmnav/core/se3.h"

#include <cmath>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "itmnav/core/errors.h"

namespace itmnav {
namespace {

// Below this angle the series forms of the SE(3) coefficients are used (their closed forms
// cancel catastrophically); the truncation error is then below 1e-16.
constexpr double kSmallAngle = 1e-5;

// V(phi) of the SE(3) exponential, t = V rho, and its inverse.
Eigen::Matrix3d leftJacobianSo3(const Vector& phi) {
  const double th = phi.norm();
  const Eigen::Matrix3d k = skew(phi);
  if (th < kSmallAngle) return Eigen::Matrix3d::Identity() + 0.5 * k + k * k / 6.0;
  const double th2 = th * th;
  return Eigen::Matrix3d::Identity() + (1 - std::cos(th)) / th2 * k + (th - std::sin(th)) / (th2 * th) * k * k;
}

Eigen::Matrix3d leftJacobianSo3Inverse(const Vector& phi) {
  const double th = phi.norm();
  const Eigen::Matrix3d k = skew(phi);
  if (th < kSmallAngle) return Eigen::Matrix3d::Identity() - 0.5 * k + k * k / 12.0;
  const double half = 0.5 * th;
  // 1/th^2 (1 - (th/2) cot(th/2)), the coefficient of k^2.
  const double c = (1 - half * std::cos(half) / std::sin(half)) / (th * th);
  return Eigen::Matrix3d::Identity() - 0.5 * k + c * k * k;
}

}  // namespace

Eigen::Matrix3d skew(const Vector& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

Eigen::Matrix3d so3Exp(const Vector& phi) {
  const double th = phi.norm();
  if (th < kSmallAngle) {
    const Eigen::Matrix3d k = skew(phi);
    return Eigen::Matrix3d::Identity() + k + 0.5 * k * k;
  }
  return Eigen::AngleAxisd(th, phi / th).toRotationMatrix();
}

Vector so3Log(const Eigen::Matrix3d& rotation) {
  // Eigen's conversion goes through the quaternion, which stays accurate near 0 and pi.
  const Eigen::AngleAxisd aa(Eigen::Quaterniond(rotation).normalized());
  double angle = aa.angle();
  Vector axis = aa.axis();
  if (angle > M_PI) {  // the same rotation, the other way round
    angle = 2 * M_PI - angle;
    axis = -axis;
  }
  return angle * axis;
}

Pose se3Exp(const Tangent6& xi) {
  const Vector rho = xi.head<3>(), phi = xi.tail<3>();
  Pose t = Pose::Identity();
  t.linear() = so3Exp(phi);
  t.translation() = leftJacobianSo3(phi) * rho;
  return t;
}

Tangent6 se3Log(const Pose& pose) {
  const Vector phi = so3Log(pose.linear());
  Tangent6 xi;
  xi.head<3>() = leftJacobianSo3Inverse(phi) * pose.translation();
  xi.tail<3>() = phi;
  return xi;
}

Matrix6 adjoint(const Pose& pose) {
  const Eigen::Matrix3d r = pose.linear();
  Matrix6 ad = Matrix6::Zero();
  ad.topLeftCorner<3, 3>() = r;
  ad.topRightCorner<3, 3>() = skew(pose.translation()) * r;
  ad.bottomRightCorner<3, 3>() = r;
  return ad;
}

PoseWithCovariance compose(const PoseWithCovariance& a, const PoseWithCovariance& b) {
  // T = A exp(xa) B exp(xb) = A B exp(Ad(B^-1) xa) exp(xb), to first order A B exp(Ad(B^-1) xa + xb).
  const Matrix6 ad = adjoint(b.pose.inverse());
  return {a.pose * b.pose, ad * a.covariance * ad.transpose() + b.covariance};
}

PoseWithCovariance inverse(const PoseWithCovariance& a) {
  // (A exp(x))^-1 = exp(-x) A^-1 = A^-1 exp(-Ad(A) x).
  const Matrix6 ad = adjoint(a.pose);
  return {a.pose.inverse(), ad * a.covariance * ad.transpose()};
}

PoseWithCovariance between(const PoseWithCovariance& a, const PoseWithCovariance& b) {
  return compose(inverse(a), b);
}

PoseWithCovariance withDiagonalCovariance(const Pose& pose, const Tangent6& variances) {
  return {pose, variances.asDiagonal()};
}

double normalisedErrorSquared(const PoseWithCovariance& estimate, const Pose& truth) {
  const Tangent6 xi = se3Log(estimate.pose.inverse() * truth);
  const Eigen::FullPivLU<Matrix6> lu(estimate.covariance);
  if (!lu.isInvertible()) throw InvalidArgument("normalisedErrorSquared: the covariance is singular");
  return xi.dot(lu.solve(xi));
}

}  // namespace itmnav
