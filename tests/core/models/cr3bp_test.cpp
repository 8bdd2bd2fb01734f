// The spatial circular restricted three-body problem (models/cr3bp.hpp): H = ((px + y)^2 +
// (py - x)^2 + pz^2) / 2 + U(x, y, z) in the rotating frame. On z = pz = 0 it is the planar
// problem (pcr3bp) to round-off, drag included; at L1 / L2 its N-DOF normal form holds the
// planar saddle's lambda and omega_p (the 2-DOF pcr3bp normal form) and the vertical
// frequency omega_z = sqrt(mu_bar), mu_bar = mu / |x - 1 + mu|^3 + (1 - mu) / |x + mu|^3
// (Richardson's c2); in the Earth-Moon problem omega_z and omega_p differ by 3 %.

#include "escape/core/models/cr3bp.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "escape/core/equilibrium.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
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
    const auto system = entry.make_two_dof_system(values);
    const char* name = point == 1 ? "L1" : "L2";
    const TwoDofSaddle planar =
        analyze_saddle(*system, State(find_equilibrium(entry, values, name).guess));
    const double mu = preset == std::string("sun-jupiter") ? kSunJupiterMu : kEarthMoonMu;
    const double x = planar.state()[0];
    const MatrixXd hessian = spatial_hessian(mu, x);
    // The model's own linearization at its L point is the closed form's.
    const ModelEntry& spatial = find_model("cr3bp");
    const ParameterValues spatial_values = spatial.resolve({{"preset", preset}});
    const Saddle model_saddle =
        analyze_saddle(*spatial.make_system(spatial_values),
                       find_equilibrium(spatial, spatial_values, name).guess);
    EXPECT_NEAR(model_saddle.state()[0], x, 1e-13);
    EXPECT_LT((model_saddle.linearization.hessian - hessian).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_NEAR(model_saddle.normal_form.lambda, planar.normal_form.lambda,
                1e-12 * planar.normal_form.lambda);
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

// On the invariant plane z = pz = 0 every evaluation of the spatial model restricts to the
// planar model's: the same operations, so the same numbers to round-off (here exactly).
TEST(Cr3bp, ThePlanarPartIsThePlanarProblemToRoundOff) {
  const ModelEntry& planar = find_model("pcr3bp");
  const ModelEntry& spatial = find_model("cr3bp");
  const int planar_index[4] = {0, 1, 3, 4};
  for (const auto& overrides : std::vector<std::map<std::string, std::string>>{
           {{"preset", "sun-jupiter"}},
           {{"preset", "earth-moon"}, {"drag", "internal"}, {"c_h", "0.01"}},
           {{"preset", "earth-moon"}, {"drag", "external"}, {"c_h", "0.003"}}}) {
    SCOPED_TRACE(overrides.rbegin()->second);
    const auto p = planar.make_two_dof_system(planar.resolve(overrides));
    const auto s = spatial.make_system(spatial.resolve(overrides));
    for (const State& z : {State(0.83, 0.02, -0.01, 0.85), State(-0.4, 0.7, -0.69, -0.41),
                           State(1.1, -0.05, 0.03, 1.12)}) {
      Eigen::VectorXd z3 = Eigen::VectorXd::Zero(6);
      for (int i = 0; i < 4; ++i) z3[planar_index[i]] = z[i];
      EXPECT_EQ(s->hamiltonian(z3), p->hamiltonian(z));
      const Eigen::VectorXd g = s->hamiltonian_gradient(z3);
      const Eigen::MatrixXd h = s->hamiltonian_hessian(z3);
      const Eigen::VectorXd f = s->vector_field(z3);
      const Eigen::MatrixXd jac = s->vector_field_jacobian(z3);
      const State gp = p->hamiltonian_gradient(z);
      const Matrix4 hp = p->hamiltonian_hessian(z);
      const State fp = p->vector_field(z);
      const Matrix4 jp = p->vector_field_jacobian(z);
      for (int i = 0; i < 4; ++i) {
        EXPECT_NEAR(g[planar_index[i]], gp[i], 1e-15 * std::max(1.0, std::abs(gp[i])));
        EXPECT_NEAR(f[planar_index[i]], fp[i], 1e-15 * std::max(1.0, std::abs(fp[i])));
        for (int j = 0; j < 4; ++j) {
          EXPECT_NEAR(h(planar_index[i], planar_index[j]), hp(i, j),
                      1e-14 * std::max(1.0, std::abs(hp(i, j))));
          EXPECT_NEAR(jac(planar_index[i], planar_index[j]), jp(i, j),
                      1e-14 * std::max(1.0, std::abs(jp(i, j))));
        }
      }
      // The plane is invariant: no force out of it, and the vertical block decouples.
      EXPECT_EQ(f[2], 0.0);
      EXPECT_EQ(f[5], 0.0);
      for (int i = 0; i < 4; ++i) {
        EXPECT_EQ(jac(2, planar_index[i]), 0.0);
        EXPECT_EQ(jac(5, planar_index[i]), 0.0);
      }
    }
    // The equilibria L1..L5 (external drag moves L1..L3 off the axis) are the planar ones.
    for (const NamedEquilibrium& e : spatial.equilibria(spatial.resolve(overrides))) {
      SCOPED_TRACE(e.name);
      const ParameterValues pv = planar.resolve(overrides);
      const State zp =
          solve_equilibrium(*p, State(find_equilibrium(planar, pv, e.name).guess)).state;
      const Eigen::VectorXd zs = solve_equilibrium(*s, e.guess).state;
      for (int i = 0; i < 4; ++i) EXPECT_NEAR(zs[planar_index[i]], zp[i], 1e-13);
      EXPECT_LT(std::abs(zs[2]) + std::abs(zs[5]), 1e-15);
    }
  }
}

TEST(Cr3bp, DragIsThePlanarDragWithItsVerticalComponent) {
  const ModelEntry& spatial = find_model("cr3bp");
  Eigen::VectorXd z(6);
  z << 0.8, 0.1, 0.05, -0.1, 0.9, 0.02;
  const auto internal =
      spatial.make_system(spatial.resolve({{"drag", "internal"}, {"c_h", "0.5"}}));
  const auto external =
      spatial.make_system(spatial.resolve({{"drag", "external"}, {"c_h", "0.5"}}));
  EXPECT_LT(
      (internal->generalized_force(z) - -0.5 * Eigen::Vector3d(z[3] + z[1], z[4] - z[0], z[5]))
          .cwiseAbs()
          .maxCoeff(),
      1e-16);
  EXPECT_LT((external->generalized_force(z) - -0.5 * Eigen::Vector3d(z[3], z[4], z[5]))
                .cwiseAbs()
                .maxCoeff(),
            1e-16);
  EXPECT_FALSE(internal->is_conservative());
  EXPECT_TRUE(spatial.make_system(spatial.resolve())->is_conservative());
  EXPECT_THROW(spatial.make_system(spatial.resolve({{"c_h", "0.1"}})), std::invalid_argument);
}

TEST(Cr3bp, ACollisionIsAnErrorNamingThePrimary) {
  const ModelEntry& spatial = find_model("cr3bp");
  const auto system = spatial.make_system(spatial.resolve());
  Eigen::VectorXd z = Eigen::VectorXd::Zero(6);
  z[0] = 1.0 - kSunJupiterMu;
  try {
    system->hamiltonian(z);
    FAIL() << "no exception";
  } catch (const CollisionError& e) {
    EXPECT_NE(std::string(e.what()).find("collision with primary m2 at (x, y, z)"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace escape
