// The N-DOF normal form on the spatial circular restricted three-body problem at its
// collinear points: H = ((px + y)^2 + (py - x)^2 + pz^2) / 2 + U(x, y, z) in the rotating
// frame. At z = pz = 0 the planar problem decouples, so the spectrum at L1 / L2 must hold the
// planar saddle's lambda and omega_p (the 2-DOF pcr3bp normal form) and the vertical
// frequency omega_z = sqrt(mu_bar), mu_bar = mu / |x - 1 + mu|^3 + (1 - mu) / |x + mu|^3
// (Richardson's c2); in the Earth-Moon problem omega_z and omega_p differ by 3 %.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "escape/core/model_registry.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/symplectic_normal_form.hpp"

namespace escape {
namespace {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;

// Hess H of the spatial problem at an equilibrium on the x axis: the kinetic part
// ((px + y)^2 + (py - x)^2 + pz^2) / 2 and U = -(x^2 + y^2) / 2 - sum m_i / r_i, whose
// Hessian is -diag(1, 1, 0) - sum m_i (3 d_i d_i^T - r_i^2 I) / r_i^5.
MatrixXd spatial_hessian(double mu, double x) {
  MatrixXd h = MatrixXd::Zero(6, 6);
  // Kinetic: d2/dq2 = diag(1, 1, 0); d2/dp2 = I; mixed: d2/(dy dpx) = 1, d2/(dx dpy) = -1.
  h(0, 0) = 1.0;
  h(1, 1) = 1.0;
  h.bottomRightCorner(3, 3).setIdentity();
  h(1, 3) = h(3, 1) = 1.0;
  h(0, 4) = h(4, 0) = -1.0;
  Matrix3d u = -Vector3d(1.0, 1.0, 0.0).asDiagonal().toDenseMatrix();
  for (const auto& [mass, position] : {std::pair{1.0 - mu, -mu}, std::pair{mu, 1.0 - mu}}) {
    const Vector3d d(x - position, 0.0, 0.0);
    const double r = d.norm();
    u -= mass * (3.0 * d * d.transpose() - r * r * Matrix3d::Identity()) / std::pow(r, 5);
  }
  h.topLeftCorner(3, 3) += u;
  return h;
}

TEST(SpatialCr3bp, CollinearPointsHoldThePlanarSaddleAndTheVerticalFrequency) {
  for (const auto& [preset, point] : {std::pair{"sun-jupiter", 1}, std::pair{"sun-jupiter", 2},
                                      std::pair{"earth-moon", 1}, std::pair{"earth-moon", 2}}) {
    const ModelEntry& entry = find_model("pcr3bp");
    const ParameterValues values = entry.resolve({{"preset", preset}});
    const auto system = entry.make_system(values);
    const char* name = point == 1 ? "L1" : "L2";
    const Saddle planar = analyze_saddle(*system, find_equilibrium(entry, values, name).guess);
    const double mu = preset == std::string("sun-jupiter") ? kSunJupiterMu : kEarthMoonMu;
    const double x = planar.state()[0];
    const MatrixXd hessian = spatial_hessian(mu, x);
    // The planar block of the spatial Hessian is the planar problem's (x, y, px, py).
    const int planar_index[4] = {0, 1, 3, 4};
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) {
        EXPECT_NEAR(hessian(planar_index[i], planar_index[j]), planar.linearization.hessian(i, j),
                    1e-9 * std::max(1.0, std::abs(planar.linearization.hessian(i, j))));
      }
    }
    const SymplecticNormalForm nf =
        symplectic_normal_form(symplectic_matrix(3) * hessian, MatrixXd::Zero(6, 6));
    SCOPED_TRACE(preset);
    SCOPED_TRACE(name);
    const double omega_z = std::sqrt(Pcr3bp::mu_bar(mu, x));
    const double omega_p = planar.normal_form.omega_p;
    EXPECT_NEAR(nf.lambda, planar.normal_form.lambda, 1e-9 * nf.lambda);
    ASSERT_EQ(nf.omegas.size(), 2u);
    EXPECT_NEAR(nf.omegas[0], std::min(omega_z, omega_p), 1e-9);
    EXPECT_NEAR(nf.omegas[1], std::max(omega_z, omega_p), 1e-9);
    EXPECT_EQ(nf.krein_signs, (std::vector<int>{1, 1}));
    EXPECT_LT(nf.symplectic_error, 1e-12);
    EXPECT_LT(nf.normal_form_error, 1e-10);
    // The vertical mode's columns lie in (z, pz) alone.
    const int vertical = omega_z < omega_p ? 1 : 2;
    for (const int column : {vertical, 3 + vertical}) {
      const double out_of_plane = std::hypot(nf.C(2, column), nf.C(5, column));
      EXPECT_NEAR(out_of_plane, nf.C.col(column).norm(), 1e-12 * out_of_plane);
    }
  }
}

}  // namespace
}  // namespace escape
