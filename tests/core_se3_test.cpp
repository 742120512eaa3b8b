// SE(3) with uncertainty (core/se3.h): exp/log, adjoints, and the covariance of compositions and
// inverses against numerical Jacobians and Monte Carlo on random poses (fixed, printed seeds).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <random>

#include "itmnav/core/errors.h"
#include "itmnav/core/se3.h"

namespace itmnav {
namespace {

struct Sampler {
  explicit Sampler(unsigned seed) : rng(seed) {}
  double normal() { return gauss(rng); }
  Tangent6 tangent(double translation, double rotation) {
    Tangent6 xi;
    for (int i = 0; i < 3; ++i) xi[i] = translation * normal();
    for (int i = 3; i < 6; ++i) xi[i] = rotation * normal();
    return xi;
  }
  Pose pose() { return se3Exp(tangent(3.0, 1.0)); }
  /// A random symmetric positive definite covariance of about `scale` per axis.
  Matrix6 covariance(double scale) {
    Matrix6 a;
    for (int i = 0; i < 36; ++i) a(i) = normal();
    return scale * (a * a.transpose() / 6.0 + 0.1 * Matrix6::Identity());
  }
  std::mt19937_64 rng;
  std::normal_distribution<double> gauss{0.0, 1.0};
};

double poseDifference(const Pose& a, const Pose& b) { return se3Log(a.inverse() * b).norm(); }

TEST(Se3, ExpAndLogAreInverse) {
  Sampler s(11);
  for (int i = 0; i < 500; ++i) {
    Tangent6 xi = s.tangent(5.0, 1.0);
    if (xi.tail<3>().norm() > 3.0) xi.tail<3>() *= 3.0 / xi.tail<3>().norm();
    EXPECT_LT((se3Log(se3Exp(xi)) - xi).norm(), 1e-9) << "seed 11, sample " << i;
    const Pose t = s.pose();
    EXPECT_LT(poseDifference(se3Exp(se3Log(t)), t), 1e-9);
  }
  // Tiny and near-pi rotations take the series and the quaternion paths.
  for (double angle : {0.0, 1e-12, 1e-7, 1e-5, 1e-3, M_PI - 1e-6, M_PI - 1e-3}) {
    Tangent6 xi;
    xi << 1.0, -2.0, 0.5, angle * Vector(1, 2, 3).normalized();
    EXPECT_LT((se3Log(se3Exp(xi)) - xi).norm(), 1e-7) << "angle " << angle;
  }
}

TEST(Se3, ExpOfARotationAndTranslationMatchesEigen) {
  Tangent6 xi;
  xi << 0.0, 0.0, 0.0, 0.0, 0.0, M_PI / 2;
  const Pose r = se3Exp(xi);
  EXPECT_TRUE(r.linear().isApprox(Eigen::AngleAxisd(M_PI / 2, Vector::UnitZ()).toRotationMatrix(), 1e-12));
  xi << 1.0, 2.0, 3.0, 0.0, 0.0, 0.0;
  EXPECT_TRUE(se3Exp(xi).translation().isApprox(Vector(1, 2, 3), 1e-12));
}

TEST(Se3, AdjointMovesAPerturbationAcrossAPose) {
  Sampler s(12);
  for (int i = 0; i < 100; ++i) {
    const Pose t = s.pose();
    const Tangent6 xi = s.tangent(0.5, 0.3);
    EXPECT_LT(poseDifference(t * se3Exp(xi) * t.inverse(), se3Exp(adjoint(t) * xi)), 1e-9);
  }
}

// Column k of the Jacobian of f at 0, by central differences: log(f(0)^-1 f(eps e_k)) / eps.
template <typename F>
Matrix6 numericalJacobian(F f) {
  const double eps = 1e-6;
  Matrix6 j;
  const Pose f0 = f(Tangent6::Zero());
  for (int k = 0; k < 6; ++k) {
    Tangent6 d = Tangent6::Zero();
    d[k] = eps;
    j.col(k) = (se3Log(f0.inverse() * f(d)) - se3Log(f0.inverse() * f(-d))) / (2 * eps);
  }
  return j;
}

TEST(Se3, CompositionAndInverseJacobiansMatchNumericalOnes) {
  Sampler s(13);
  for (int i = 0; i < 50; ++i) {
    const Pose a = s.pose(), b = s.pose();
    // A exp(d) B = A B exp(Ad(B^-1) d);  A B exp(d) = A B exp(d);  (A exp(d))^-1 = A^-1 exp(-Ad(A) d).
    const Matrix6 ja = numericalJacobian([&](const Tangent6& d) { return Pose(a * se3Exp(d) * b); });
    const Matrix6 jb = numericalJacobian([&](const Tangent6& d) { return Pose(a * b * se3Exp(d)); });
    const Matrix6 ji = numericalJacobian([&](const Tangent6& d) { return Pose((a * se3Exp(d)).inverse()); });
    EXPECT_LT((ja - adjoint(b.inverse())).norm(), 1e-6);
    EXPECT_LT((jb - Matrix6::Identity()).norm(), 1e-6);
    EXPECT_LT((ji + adjoint(a)).norm(), 1e-6);
    // The covariances compose with exactly those Jacobians.
    const Matrix6 ca = s.covariance(1e-3), cb = s.covariance(1e-3);
    const PoseWithCovariance ab = compose({a, ca}, {b, cb});
    EXPECT_LT((ab.covariance - (ja * ca * ja.transpose() + cb)).norm(), 1e-8);
    const PoseWithCovariance ai = inverse({a, ca});
    EXPECT_LT((ai.covariance - ji * ca * ji.transpose()).norm(), 1e-8);
    EXPECT_LT(poseDifference(between({a, ca}, {b, cb}).pose, a.inverse() * b), 1e-9);
  }
}

// Draws T = mean exp(L n) for n ~ N(0, I), L L^T = covariance.
Pose drawPose(Sampler& s, const PoseWithCovariance& p) {
  const Eigen::LLT<Matrix6> llt(p.covariance);
  Tangent6 n;
  for (int k = 0; k < 6; ++k) n[k] = s.normal();
  return p.pose * se3Exp(llt.matrixL() * n);
}

Matrix6 sampleCovariance(const std::vector<Tangent6>& xs) {
  Tangent6 mean = Tangent6::Zero();
  for (const auto& x : xs) mean += x;
  mean /= double(xs.size());
  Matrix6 c = Matrix6::Zero();
  for (const auto& x : xs) c += (x - mean) * (x - mean).transpose();
  return c / double(xs.size() - 1);
}

TEST(Se3, PropagatedCovariancesMatchMonteCarlo) {
  const unsigned seed = 14;
  Sampler s(seed);
  const int draws = 20000;
  for (int trial = 0; trial < 5; ++trial) {
    const PoseWithCovariance a{s.pose(), s.covariance(1e-4)}, b{s.pose(), s.covariance(1e-4)};
    const PoseWithCovariance ab = compose(a, b), ai = inverse(a);
    std::vector<Tangent6> e_ab, e_ai;
    double nees = 0;
    for (int i = 0; i < draws; ++i) {
      const Pose ta = drawPose(s, a), tb = drawPose(s, b);
      e_ab.push_back(se3Log(ab.pose.inverse() * (ta * tb)));
      e_ai.push_back(se3Log(ai.pose.inverse() * ta.inverse()));
      nees += normalisedErrorSquared(ab, ta * tb);
    }
    const Matrix6 mc_ab = sampleCovariance(e_ab), mc_ai = sampleCovariance(e_ai);
    EXPECT_LT((mc_ab - ab.covariance).norm() / ab.covariance.norm(), 0.05) << "seed " << seed << ", trial " << trial;
    EXPECT_LT((mc_ai - ai.covariance).norm() / ai.covariance.norm(), 0.05) << "seed " << seed << ", trial " << trial;
    EXPECT_NEAR(nees / draws, 6.0, 0.2) << "seed " << seed << ", trial " << trial;
  }
}

TEST(Se3, NormalisedErrorRefusesASingularCovariance) {
  EXPECT_THROW(normalisedErrorSquared({Pose::Identity(), Matrix6::Zero()}, Pose::Identity()), InvalidArgument);
}

}  // namespace
}  // namespace itmnav
