// McGehee representation: the circles a+-, b and the zones on the bounding spheres
// (sections 2.2, 3.1.3, 4.1.3).

#include "escape/core/mcgehee.hpp"

#include <gtest/gtest.h>

#include "test_support.hpp"

namespace escape {
namespace {

using testing::ball;

struct Spheres {
  SaddleNormalForm nf;
  std::vector<McGeheeSphere> spheres;
};

Spheres spheres_for(double omega, double c_d, double h, double c) {
  const TwoDofLinearization lin = testing::linearize_ball(ball(omega, c_d));
  Spheres s{compute_normal_form(lin), {}};
  McGeheeOptions options;
  options.c = c;
  s.spheres = mcgehee_spheres(LinearTransitionBoundary(lin, s.nf, h), options);
  return s;
}

TEST(McGehee, ConservativeCirclesAreLatitudes) {
  const double h = 0.01, c = 0.05;
  const Spheres s = spheres_for(0.0, 0.0, h, c);
  ASSERT_EQ(s.spheres.size(), 2u);
  const double scale = std::sqrt(s.nf.lambda / (2 * s.nf.omega_p));
  for (const McGeheeSphere& sphere : s.spheres) {
    const double a = sphere.index == 1 ? c : -c;
    ASSERT_FALSE(sphere.a_plus.empty());
    for (const auto& p : sphere.a_plus) {
      EXPECT_NEAR(p.norm(), sphere.radius, 1e-12);
      EXPECT_NEAR(p[0], scale * a, 1e-12);  // q1 = 0: p1 = a, x1 = scale a
    }
    for (const auto& p : sphere.a_minus) EXPECT_NEAR(p[0], -scale * a, 1e-12);  // p1 = 0
    for (const auto& p : sphere.b) EXPECT_NEAR(p[0], 0.0, 1e-12);               // equator
  }
}

// Section 3.1.3: a1+ at (q1, p1) = (k_p, 1) c / (1 - k_p), a1- at (-1, k_p) c / (1 + k_p),
// b unchanged by damping.
TEST(McGehee, StationaryDampedCirclesMatchThePaper) {
  const double h = 0.01, c = 0.05, c_d = 0.8;
  const Spheres s = spheres_for(0.0, c_d, h, c);
  const double c_h = c_d / 1.4, l = s.nf.lambda;
  const double k_p = c_h / (2 * l + std::sqrt(c_h * c_h + 4 * l * l));
  const McGeheeSphere& n1 = s.spheres[0];
  ASSERT_EQ(n1.index, 1);
  for (const auto& p : n1.a_plus) {
    const State z = s.nf.to_normal(n1.state_of(p, s.nf));
    EXPECT_NEAR(z[0], k_p * c / (1 - k_p), 1e-12);
    EXPECT_NEAR(z[2], c / (1 - k_p), 1e-12);
  }
  for (const auto& p : n1.a_minus) {
    const State z = s.nf.to_normal(n1.state_of(p, s.nf));
    EXPECT_NEAR(z[0], -c / (1 + k_p), 1e-12);
    EXPECT_NEAR(z[2], k_p * c / (1 + k_p), 1e-12);
  }
  for (const auto& p : n1.b) EXPECT_NEAR(p[0], 0.0, 1e-12);
}

TEST(McGehee, RotatingDampedCirclesAreTilted) {
  const Spheres s = spheres_for(1.0, 0.8, 0.01, 0.05);
  for (const McGeheeSphere& sphere : s.spheres) {
    double lo = 1e9, hi = -1e9;
    for (const auto& p : sphere.a_plus) {
      lo = std::min(lo, p[0]);
      hi = std::max(hi, p[0]);
    }
    EXPECT_GT(hi - lo, 1e-3 * sphere.radius) << "a+ should not be a latitude circle";
  }
}

TEST(McGehee, ZonesAgreeWithTheClassifierAndTheFlowDirection) {
  const double h = 0.01, c = 0.05;
  for (double omega : {0.0, 1.0}) {
    for (double c_d : {0.0, 0.8}) {
      const TwoDofLinearization lin = testing::linearize_ball(ball(omega, c_d));
      const SaddleNormalForm nf = compute_normal_form(lin);
      const LinearTransitionBoundary boundary(lin, nf, h);
      McGeheeOptions options;
      options.c = c;
      int counts[4] = {0, 0, 0, 0};
      for (const McGeheeSphere& sphere : mcgehee_spheres(boundary, options)) {
        for (std::size_t k = 0; k < sphere.samples.size(); ++k) {
          const State& dz = sphere.sample_states[k];
          EXPECT_NEAR(boundary.quadratic_energy(dz), h, 1e-13);
          const State z = nf.to_normal(dz);
          EXPECT_NEAR(z[2] - z[0], sphere.index == 1 ? c : -c, 1e-12);
          const bool entering =
              sphere.index == 1 ? (nf.to_normal(lin.A * dz)[2] - nf.to_normal(lin.A * dz)[0]) < 0
                                : (nf.to_normal(lin.A * dz)[2] - nf.to_normal(lin.A * dz)[0]) > 0;
          const McGeheeZone zone = sphere.zones[k];
          EXPECT_EQ(entering, zone == McGeheeZone::kTransitEntering ||
                                  zone == McGeheeZone::kNonTransitEntering);
          ++counts[static_cast<int>(zone)];
        }
      }
      for (int z = 0; z < 4; ++z) EXPECT_GT(counts[z], 0) << "zone " << z;
    }
  }
}

}  // namespace
}  // namespace escape
