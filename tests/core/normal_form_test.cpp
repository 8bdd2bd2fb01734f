// The symplectic normal form, checked against the paper's closed forms (sections 3.1, 4.1
// and appendix A.3). Disagreements with the printed formulas are recorded in
// docs/paper-typos.md; the assertions below state what the derivation confirms.

#include "escape/core/normal_form.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "escape/core/errors.hpp"
#include "test_support.hpp"

namespace escape {
namespace {

using testing::ball;
using testing::ball_normal_form;
using testing::max_abs;

double cx_of(const BallParameters& p) {
  return -p.g * p.k1 / p.I;
}
double cy_of(const BallParameters& p) {
  return -p.g * p.k2 / p.I;
}

TEST(NormalForm, SymplecticAcrossAParameterSweep) {
  int cases = 0;
  for (double inertia : {1.0, 1.4}) {
    for (double omega : {0.0, 0.25, 0.5, 1.0, 2.0, 3.0, 4.0, 5.0}) {
      for (double c_d : {0.0, 0.01, 0.1, 1.0, 5.0, 20.0, 100.0}) {
        for (BallDamping kind : {BallDamping::kInternal, BallDamping::kExternal}) {
          const SaddleNormalForm nf = ball_normal_form(ball(omega, c_d, inertia, kind));
          const Matrix4 J = symplectic_matrix();
          EXPECT_LT(max_abs(nf.C.transpose() * J * nf.C - J), 1e-12)
              << "I " << inertia << " omega " << omega << " c_d " << c_d;
          EXPECT_LT(nf.symplectic_error, 1e-12);
          EXPECT_LT(nf.normal_form_error, 1e-12 * nf.lambda);
          EXPECT_LT(max_abs(nf.C * nf.C_inverse - Matrix4::Identity()), 1e-12);
          ++cases;
        }
      }
    }
  }
  EXPECT_EQ(cases, 224);
}

TEST(NormalForm, StationaryBallClosedForms) {
  for (double inertia : {1.0, 1.4}) {
    for (double c_d : {0.0, 0.3, 2.0}) {
      const BallParameters p = ball(0.0, c_d, inertia);
      const SaddleNormalForm nf = ball_normal_form(p);
      const double cx = cx_of(p), cy = cy_of(p), c_h = c_d / inertia;
      EXPECT_NEAR(nf.lambda, std::sqrt(cx), 1e-12 * std::sqrt(cx));
      EXPECT_NEAR(nf.omega_p, std::sqrt(-cy), 1e-12 * std::sqrt(-cy));
      // Eq. (standard_damping_matrix).
      Matrix4 standard;
      standard << 0.5, 0, 0.5, 0, 0, 0, 0, 0, 0.5, 0, 0.5, 0, 0, 0, 0, 1;
      EXPECT_LT(max_abs(nf.Delta + c_h * standard), 1e-12 * (1 + c_h));
      EXPECT_FALSE(nf.coupled);
      EXPECT_LT(nf.coupling_size, 1e-13 * (1 + c_h));

      // Eq. (B: symp tranform), in the paper's re-scaled variables.
      const double l = nf.lambda, w = nf.omega_p;
      const double s1 = std::sqrt(2 * l * ((cx - cy) * l * l - cx * cy + cy * cy));
      const double s2 = std::sqrt(w * ((cx - cy) * w * w + cx * cx - cx * cy));
      Matrix4 C;
      C << (l * l - cy) / s1, 0, (-l * l + cy) / s1, 0, 0, (w * w + cx) / s2, 0, 0,
          (l * l * l - l * cy) / s1, 0, (l * l * l - l * cy) / s1, 0, 0, 0, 0,
          (w * w * w + w * cx) / s2;
      EXPECT_LT(max_abs(testing::paper_rescaled(nf.C, inertia) - C), 1e-12);
    }
  }
}

TEST(NormalForm, StationaryBallDampedSpectrum) {
  const BallParameters p = ball(0.0, 0.7, 1.4);
  const SaddleNormalForm nf = ball_normal_form(p);
  const double c_h = p.c_d / p.I, delta = c_h / 2, l = nf.lambda;
  const double root = 0.5 * std::sqrt(c_h * c_h + 4 * l * l);
  ASSERT_EQ(nf.damped.type, DampedSaddleType::kSaddleFocus) << nf.damped.description;
  EXPECT_NEAR(nf.damped.beta1, -delta + root, 1e-12 * l);
  EXPECT_NEAR(nf.damped.beta2, delta + root, 1e-12 * l);
  EXPECT_NEAR(nf.damped.delta, delta, 1e-12 * l);
  EXPECT_NEAR(nf.damped.omega_d, nf.omega_p * std::sqrt(1 - std::pow(delta / nf.omega_p, 2)),
              1e-12 * l);
  // The stable saddle direction in normal-form coordinates is the line q1 = k_p p1.
  const double k_p = c_h / (2 * l + std::sqrt(c_h * c_h + 4 * l * l));
  const State u2 = nf.to_normal(nf.damped.basis.col(1));
  EXPECT_NEAR(u2[0] / u2[2], k_p, 1e-12);
  EXPECT_NEAR(u2[1], 0.0, 1e-13);
  EXPECT_NEAR(u2[3], 0.0, 1e-13);
  // The left eigenvector measures the unstable coefficient: n . u1 = 1, n . u_i = 0.
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(nf.damped.unstable_left.dot(nf.damped.basis.col(i)), i == 0 ? 1.0 : 0.0, 1e-12);
  }
}

TEST(NormalForm, LightDampingIsASaddleFocusContinuousInTheDamping) {
  // The focus decays at delta = c_d / (2 I) (exactly, for the stationary ball), down to
  // damping far below the round-off of the eigenvalues of A; the type stays saddle x focus
  // and the saddle's rates tend to lambda.
  for (BallDamping kind : {BallDamping::kInternal, BallDamping::kExternal}) {
    for (double omega : {0.0, 1.0}) {
      const SaddleNormalForm conservative = ball_normal_form(ball(omega, 0.0, 1.4, kind));
      const double reference = ball_normal_form(ball(omega, 1e-6, 1.4, kind)).damped.delta / 1e-6;
      for (double c_d : {1e-8, 1e-10, 1e-12, 1e-20, 1e-100, 1e-300}) {
        const SaddleNormalForm nf = ball_normal_form(ball(omega, c_d, 1.4, kind));
        ASSERT_EQ(nf.damped.type, DampedSaddleType::kSaddleFocus)
            << "omega " << omega << " c_d " << c_d << ": " << nf.damped.description;
        EXPECT_GT(nf.damped.delta, 0.0);
        EXPECT_NEAR(nf.damped.delta / c_d, reference, 1e-6 * reference) << c_d;
        if (omega == 0.0) {
          EXPECT_NEAR(nf.damped.delta, c_d / (2 * 1.4), 1e-12 * c_d) << c_d;
        }
        EXPECT_NEAR(nf.damped.beta1, conservative.lambda, 1e-6 * conservative.lambda + c_d);
        EXPECT_NEAR(nf.damped.omega_d, conservative.omega_p, 1e-9 * conservative.omega_p);
        EXPECT_TRUE(nf.damped.unstable_left.allFinite());
        EXPECT_NEAR(nf.damped.unstable_left.dot(nf.damped.basis.col(0)), 1.0, 1e-12);
      }
    }
  }
}

TEST(NormalForm, AntiDampingOfTheCentreIsNoSaddleHoweverSmall) {
  // Energy fed into the centre (the damping's sign reversed): an unstable focus, not a
  // damped saddle.
  for (double c_d : {1e-3, 1e-12, 1e-300}) {
    TwoDofLinearization lin = testing::linearize_ball(ball(0.0, c_d, 1.4));
    lin.D = -lin.D;
    lin.A = lin.M + lin.D;
    const SaddleNormalForm nf = compute_normal_form(lin);
    EXPECT_EQ(nf.damped.type, DampedSaddleType::kNotSaddle) << c_d << ": " << nf.damped.description;
  }
}

TEST(NormalForm, RotatingBallEigenvaluesMatchAlphaFormula) {
  for (double omega : {0.5, 1.0, 2.0, 4.0}) {
    const BallParameters p = ball(omega, 0.0, 1.4);
    const SaddleNormalForm nf = ball_normal_form(p);
    const double cx = cx_of(p), cy = cy_of(p), w2 = omega * omega;
    const double root = std::sqrt((cx - cy) * (cx - cy) - 8 * (cx + cy) * w2);
    const double alpha1 = 0.5 * (cx + cy - 2 * w2 + root);
    const double alpha2 = 0.5 * (cx + cy - 2 * w2 - root);
    EXPECT_NEAR(nf.lambda * nf.lambda, alpha1, 1e-11 * alpha1);
    EXPECT_NEAR(-nf.omega_p * nf.omega_p, alpha2, 1e-11 * std::abs(alpha2));
  }
}

// Appendix A.3, eq. (R: symp tranform), in re-scaled variables, for several omega.
TEST(NormalForm, RotatingBallCMatchesTheAppendix) {
  for (double omega : {0.5, 1.0, 3.0}) {
    for (double inertia : {1.0, 1.4}) {
      const BallParameters p = ball(omega, 0.0, inertia);
      const SaddleNormalForm nf = ball_normal_form(p);
      const double cx = cx_of(p), cy = cy_of(p), w = omega, l = nf.lambda, wp = nf.omega_p;
      const double w2 = w * w, w4 = w2 * w2;
      const double s1 = std::sqrt(
          2 * l *
          ((cx - cy - 4 * w2) * l * l - cx * cy + cy * cy - cx * w2 - 3 * cy * w2 - 4 * w4));
      const double s2 = std::sqrt(
          wp * ((cx - cy + 4 * w2) * wp * wp + cx * cx - cx * cy - 3 * cx * w2 - cy * w2 - 4 * w4));
      Matrix4 C;
      C << (l * l - cy - w2) / s1, 0, (-l * l + cy + w2) / s1, -2 * w * wp / s2,  //
          -2 * l * w / s1, (wp * wp + cx + w2) / s2, -2 * l * w / s1, 0,          //
          (l * l * l - l * cy + l * w2) / s1, (w * wp * wp - w * cx - w * w2) / s2,
          (l * l * l - l * cy + l * w2) / s1, 0,  //
          (-w * l * l - w * cy - w * w2) / s1, 0, (w * l * l + w * cy + w * w2) / s1,
          (wp * wp * wp + wp * cx - w2 * wp) / s2;
      EXPECT_LT(max_abs(testing::paper_rescaled(nf.C, inertia) - C), 1e-12)
          << "omega " << omega << " I " << inertia;
    }
  }
}

// Appendix A.3, eq. (K matrix), printed for omega = 1 (its S and the 1 + c_x factors are
// S(omega = 1) and omega^2 + c_x). The diagonal blocks agree; every saddle-center coupling
// entry has the opposite sign in print (docs/paper-typos.md), so the test compares
// |K_ij| there and the signed value elsewhere.
TEST(NormalForm, RotatingBallDampingIsCoupledAndMatchesTheAppendixK) {
  const double c_d = 0.35, inertia = 1.4;
  const BallParameters p = ball(1.0, c_d, inertia);
  const SaddleNormalForm nf = ball_normal_form(p);
  EXPECT_TRUE(nf.coupled);
  EXPECT_GT(nf.coupling_size, 1e-3 * c_d);
  const Matrix4 K = nf.Delta / (c_d / inertia);

  const double cx = cx_of(p), cy = cy_of(p), l = nf.lambda, wp = nf.omega_p;
  const double S = std::sqrt((cx - cy) * (cx - cy) - 8 * (cx + cy));
  Matrix4 paper;
  const double K11 = 2 / S - 0.5;
  const double K12 = -(1 + cy) / (S * l) * std::sqrt(2 * (1 + cx) / (l * wp));
  const double K13 = (cy - cx) / (2 * S);
  const double K14 = std::sqrt(2 * wp * (1 + cx) / (S * S * l));
  const double K21 = l / S * std::sqrt(2 * wp * l / (1 + cx));
  const double K22 = -0.5 + (cx - cy - 4) / (2 * S);
  const double K41 = -1 / S * std::sqrt(2 * l * (1 + cx) / wp);
  const double K44 = -0.5 - (cx - cy + 4) / (2 * S);
  paper << K11, K12, K13, K14, K21, K22, K21, 0, K13, K12, K11, -K14, K41, 0, -K41, K44;

  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const bool coupling = (i % 2) != (j % 2);
      if (coupling) {
        EXPECT_NEAR(K(i, j), -paper(i, j), 1e-12) << "K" << i + 1 << j + 1 << " (sign flipped)";
      } else {
        EXPECT_NEAR(K(i, j), paper(i, j), 1e-12) << "K" << i + 1 << j + 1;
      }
    }
  }
  // The printed K is exactly Delta / c_h for the opposite sense of rotation (omega = -1),
  // equivalently for C with its (q2, p2) columns negated.
  const SaddleNormalForm reversed = ball_normal_form(ball(-1.0, c_d, inertia));
  EXPECT_LT(max_abs(reversed.Delta / (c_d / inertia) - paper), 1e-12);
}

TEST(NormalForm, ExternalDampingOfTheRotatingBallIsCoupledToo) {
  // Q_ext = -c_d p / I: D = -c_h diag(0, 0, 1, 1) as for the stationary surface, yet the
  // gyroscopic C mixes it into both planes.
  const SaddleNormalForm nf = ball_normal_form(ball(1.0, 0.3, 1.4, BallDamping::kExternal));
  EXPECT_TRUE(nf.coupled);
}

TEST(NormalForm, OverdampedFocusIsReportedNotThrown) {
  const BallParameters p = ball(0.0, 30.0, 1.4);  // c_h = 21.4 > 2 omega_p = 10.6
  const SaddleNormalForm nf = ball_normal_form(p);
  EXPECT_EQ(nf.damped.type, DampedSaddleType::kOverdamped);
  EXPECT_NE(nf.damped.description.find("over-damped"), std::string::npos);
  EXPECT_GT(nf.damped.beta1, 0.0);
  EXPECT_LT(nf.damped.eigenvalues[2].real(), 0.0);
  EXPECT_LT(nf.damped.eigenvalues[3].real(), 0.0);
}

TEST(NormalForm, StronglyOverdampedSaddleKeepsItsSlowUnstableRate) {
  // Under strong damping the unstable rate beta1 ~ cx / c_h is far below the largest
  // |eigenvalue| ~ c_h, yet resolved: the stationary ball's planes decouple, so beta1 and the
  // slow node rate are the roots of l^2 + c_h l - cx = 0 and l^2 + c_h l - cy = 0.
  for (double c_d : {1e5, 1e6}) {
    const BallParameters p = ball(0.0, c_d, 1.4);
    const SaddleNormalForm nf = ball_normal_form(p);
    const double cx = cx_of(p), cy = cy_of(p), c_h = c_d / p.I;
    ASSERT_EQ(nf.damped.type, DampedSaddleType::kOverdamped) << nf.damped.description;
    const double beta1 = 2.0 * cx / (c_h + std::sqrt(c_h * c_h + 4.0 * cx));
    const double slow = 2.0 * cy / (c_h + std::sqrt(c_h * c_h + 4.0 * cy));
    EXPECT_NEAR(nf.damped.beta1, beta1, 1e-6 * beta1) << "c_d " << c_d;
    EXPECT_NEAR(nf.damped.eigenvalues[3].real(), slow, 1e-6 * std::abs(slow)) << "c_d " << c_d;
    EXPECT_GT(nf.damped.beta2, 0.9 * c_h);
    // n is the left eigenvector of beta1, scaled so that n . u1 = 1.
    const TwoDofLinearization lin = testing::linearize_ball(p);
    const State& n = nf.damped.unstable_left;
    EXPECT_LT((lin.A.transpose() * n - nf.damped.beta1 * n).norm(), 1e-6 * nf.damped.beta1);
    EXPECT_NEAR(n.dot(nf.damped.basis.col(0)), 1.0, 1e-12);
  }
}

std::string spectrum_error(const BallParameters& p) {
  try {
    ball_normal_form(p);
  } catch (const SpectrumError& e) {
    return e.what();
  }
  return "";
}

TEST(NormalForm, GyroscopicallyStabilizedSaddleIsRejected) {
  // With I = 7/5 the saddle is index-1 for omega < 5.25; beyond, both effective
  // curvatures are negative and the rotation stabilizes it (center x center) until
  // omega = 6.57, after which the eigenvalues form a complex quartet.
  const std::string stabilized = spectrum_error(ball(6.0, 0.0));
  EXPECT_NE(stabilized.find("center x center"), std::string::npos) << stabilized;
  EXPECT_NE(stabilized.find("eigenvalues of M"), std::string::npos) << stabilized;
  const std::string quartet = spectrum_error(ball(7.0, 0.0));
  EXPECT_NE(quartet.find("complex saddle"), std::string::npos) << quartet;
  EXPECT_EQ(spectrum_error(ball(5.0, 0.0)), "");
}

TEST(NormalForm, DegenerateAndIndexTwoSpectraAreRejected) {
  TwoDofLinearization lin;
  lin.M = Matrix4::Zero();
  lin.A = lin.M;
  EXPECT_THROW(compute_normal_form(lin), SpectrumError);
  // H = (p1^2 + p2^2)/2 - (q1^2 + q2^2)/2: a hilltop, saddle x saddle.
  lin.hessian = Matrix4::Identity();
  lin.hessian.topLeftCorner<2, 2>() *= -1.0;
  lin.M = symplectic_matrix() * lin.hessian;
  lin.A = lin.M;
  try {
    compute_normal_form(lin);
    FAIL();
  } catch (const SpectrumError& e) {
    EXPECT_NE(std::string(e.what()).find("saddle x saddle"), std::string::npos) << e.what();
  }
  NormalFormOptions options;
  options.neck_coordinate = 2;
  EXPECT_THROW(compute_normal_form(testing::linearize_ball(ball(0, 0)), options),
               std::invalid_argument);
}

}  // namespace
}  // namespace escape
