// critical_points: every equilibrium in a box, typed by the spectra of M and A, for the
// arch (W1, W2, S1, S2, H), the ship (two capsize saddles and the upright centre) and the
// PCR3BP (L1..L5).

#include "escape/core/critical_points.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/arch.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "escape/core/models/ship.hpp"

namespace escape {
namespace {

PositionBox box(double x0, double x1, double y0, double y1) {
  PositionBox b;
  b.lower = Eigen::Vector2d(x0, y0);
  b.upper = Eigen::Vector2d(x1, y1);
  return b;
}

ParameterValues values_of(const ModelEntry& entry, std::map<std::string, std::string> overrides) {
  return resolve_parameters(entry.name, entry.parameters, overrides);
}

// A box around the symmetric arch's equilibria, from the closed forms.
PositionBox arch_box(const ArchParameters& p) {
  const ArchCoefficients c = arch_coefficients(p);
  const double xw = std::sqrt((p.N_T - c.P1()) / (c.e * c.G1));
  const double ys = std::sqrt((p.N_T - c.P2()) / (c.e * c.G2));
  return box(-1.4 * xw, 1.4 * xw, -1.5 * ys, 1.5 * ys);
}

void expect_arch_landscape(const CriticalPointsResult& r, bool damped) {
  ASSERT_EQ(r.points.size(), 5u) << r.summary.BriefReport();
  EXPECT_EQ(r.count(CriticalPointType::kCenterCenter), 2);
  EXPECT_EQ(r.count(CriticalPointType::kSaddleCenter), 2);
  EXPECT_EQ(r.count(CriticalPointType::kSaddleSaddle), 1);
  EXPECT_EQ(r.named("W1").type, CriticalPointType::kCenterCenter);
  EXPECT_EQ(r.named("W2").type, CriticalPointType::kCenterCenter);
  EXPECT_EQ(r.named("S1").type, CriticalPointType::kSaddleCenter);
  EXPECT_EQ(r.named("S2").type, CriticalPointType::kSaddleCenter);
  EXPECT_EQ(r.named("H").type, CriticalPointType::kSaddleSaddle);
  EXPECT_EQ(r.summary.from_named, 0) << "the grid alone should find all five";
  if (damped) {
    EXPECT_EQ(r.named("W1").damped_type, DampedPointType::kSink);
    EXPECT_EQ(r.named("S1").damped_type, DampedPointType::kIndex1Saddle);
    EXPECT_EQ(r.named("H").damped_type, DampedPointType::kIndex2Saddle);
  } else {
    EXPECT_EQ(r.named("S2").damped_type, DampedPointType::kConservative);
  }
  // Energies: wells lowest, hilltop highest.
  EXPECT_LT(r.named("W1").energy, r.named("S1").energy);
  EXPECT_LT(r.named("S2").energy, r.named("H").energy);
}

TEST(CriticalPoints, ArchHasTwoWellsTwoSaddlesAndAHilltop) {
  const ModelEntry& arch = find_model("arch");
  struct Case {
    std::map<std::string, std::string> overrides;
    bool damped;
  };
  const Case cases[] = {
      {{}, false},
      {{{"gamma_1", "5e-5"}, {"gamma_2", "2e-5"}}, false},
      {{{"gamma_1", "5e-5"}, {"gamma_2", "2e-5"}, {"c_d", "0.05"}}, true},
      {{{"ends", "simply-supported"}}, false},
      {{{"ends", "simply-supported"}, {"gamma_1", "-4e-5"}, {"gamma_2", "3e-5"}}, false},
  };
  for (const Case& c : cases) {
    const ParameterValues values = values_of(arch, c.overrides);
    SCOPED_TRACE(testing::PrintToString(c.overrides));
    const PositionBox b = arch_box(parameters_from<ShallowArch>(values));
    const CriticalPointsResult r = critical_points(arch, values, b);
    expect_arch_landscape(r, c.damped);
    // The same points from the bare system (no names).
    const auto system = arch.make_two_dof_system(values);
    const CriticalPointsResult bare = critical_points(*system, b);
    ASSERT_EQ(bare.points.size(), 5u);
    for (std::size_t i = 0; i < 5; ++i) {
      EXPECT_LT((bare.points[i].state - r.points[i].state).cwiseAbs().maxCoeff(), 1e-12);
      EXPECT_TRUE(bare.points[i].name.empty());
    }
  }
}

TEST(CriticalPoints, ShipHasTheCapsizeSaddlesAndTheUprightCentre) {
  const ModelEntry& ship = find_model("ship");
  for (auto overrides : {std::map<std::string, std::string>{},
                         std::map<std::string, std::string>{{"c_1", "0.1"}, {"c_2", "0.2"}}}) {
    const ParameterValues values = values_of(ship, overrides);
    const CriticalPointsResult r = critical_points(ship, values, box(-2, 2, -1, 1.5));
    ASSERT_EQ(r.points.size(), 3u) << r.summary.BriefReport();
    EXPECT_EQ(r.named("saddle-").type, CriticalPointType::kSaddleCenter);
    EXPECT_EQ(r.named("saddle+").type, CriticalPointType::kSaddleCenter);
    EXPECT_EQ(r.named("upright").type, CriticalPointType::kCenterCenter);
    EXPECT_LT((r.named("saddle+").state - State(1, 0.5, 0, 0)).norm(), 1e-12);
    EXPECT_LT((r.named("saddle-").state - State(-1, 0.5, 0, 0)).norm(), 1e-12);
    EXPECT_EQ(r.points[0].name, "saddle-");  // ordered by q1
    if (!overrides.empty()) {
      EXPECT_EQ(r.named("saddle+").damped_type, DampedPointType::kIndex1Saddle);
      EXPECT_EQ(r.named("upright").damped_type, DampedPointType::kSink);
      EXPECT_EQ(r.named("saddle+").unstable_dimension_A, 1);
    }
  }
}

TEST(CriticalPoints, Pcr3bpHasFiveLagrangePoints) {
  const ModelEntry& entry = find_model("pcr3bp");
  for (const char* preset : {"sun-jupiter", "earth-moon"}) {
    SCOPED_TRACE(preset);
    const ParameterValues values = values_of(entry, {{"preset", preset}});
    const PositionBox b = box(-1.5, 1.5, -1.2, 1.2);
    const CriticalPointsResult r = critical_points(entry, values, b);
    ASSERT_EQ(r.points.size(), 5u) << r.summary.BriefReport();
    EXPECT_EQ(r.summary.from_named, 0) << r.summary.BriefReport();
    for (const char* name : {"L1", "L2", "L3"}) {
      EXPECT_EQ(r.named(name).type, CriticalPointType::kSaddleCenter) << name;
      EXPECT_NEAR(r.named(name).state[1], 0.0, 1e-12);
    }
    for (const char* name : {"L4", "L5"}) {
      EXPECT_EQ(r.named(name).type, CriticalPointType::kCenterCenter) << name;
    }
    const double mu = parameters_from<Pcr3bp>(values).mu;
    EXPECT_NEAR(r.named("L4").state[0], 0.5 - mu, 1e-12);
    EXPECT_NEAR(r.named("L4").state[1], std::sqrt(3.0) / 2, 1e-12);
    EXPECT_EQ(r.points.front().name, "L3");
    EXPECT_EQ(r.points.back().name, "L2");
  }
}

TEST(CriticalPoints, Pcr3bpBeyondRouthsValueAndWithDrag) {
  const ModelEntry& entry = find_model("pcr3bp");
  const PositionBox b = box(-1.5, 1.5, -1.2, 1.2);
  // mu = 0.1 > 0.0385: L4, L5 are complex saddles.
  const CriticalPointsResult heavy = critical_points(entry, values_of(entry, {{"mu", "0.1"}}), b);
  ASSERT_EQ(heavy.points.size(), 5u);
  EXPECT_EQ(heavy.named("L4").type, CriticalPointType::kComplexSaddle);
  EXPECT_EQ(heavy.named("L5").type, CriticalPointType::kComplexSaddle);
  // Weak external drag: L1..L3 stay index-1 saddles (moved off the axis); L4, L5 keep a
  // center x center M and the drag makes them sinks (every eigenvalue of A but the saddle
  // pair has real part -c_h / 2).
  const ParameterValues weak =
      values_of(entry, {{"preset", "earth-moon"}, {"drag", "external"}, {"c_h", "0.002"}});
  const CriticalPointsResult r = critical_points(entry, weak, b);
  ASSERT_EQ(r.points.size(), 5u) << r.summary.BriefReport();
  for (const char* name : {"L1", "L2", "L3"}) {
    EXPECT_EQ(r.named(name).type, CriticalPointType::kSaddleCenter) << name;
    EXPECT_EQ(r.named(name).damped_type, DampedPointType::kIndex1Saddle) << name;
    EXPECT_GT(std::abs(r.named(name).state[1]), 1e-5) << name;
  }
  for (const char* name : {"L4", "L5"}) {
    EXPECT_EQ(r.named(name).type, CriticalPointType::kCenterCenter) << name;
  }
  EXPECT_EQ(r.named("L4").damped_type, DampedPointType::kSink);
  EXPECT_EQ(r.named("L5").damped_type, DampedPointType::kSink);
  // Internal (nebular) drag: nothing moves, but L4 and L5 become index-2 saddles of the
  // damped flow: a dissipation-induced instability of the gyroscopically stable points.
  const ParameterValues nebular =
      values_of(entry, {{"preset", "earth-moon"}, {"drag", "internal"}, {"c_h", "0.02"}});
  const CriticalPointsResult n = critical_points(entry, nebular, b);
  ASSERT_EQ(n.points.size(), 5u) << n.summary.BriefReport();
  for (const char* name : {"L4", "L5"}) {
    EXPECT_EQ(n.named(name).type, CriticalPointType::kCenterCenter) << name;
    EXPECT_EQ(n.named(name).damped_type, DampedPointType::kIndex2Saddle) << name;
    EXPECT_EQ(n.named(name).unstable_dimension_A, 2) << name;
  }
  EXPECT_NEAR(n.named("L1").state[1], 0.0, 1e-12);
  // Stronger drag: L3 and L4 have met in a fold and disappeared (c_h ~ 0.0088 for the
  // Earth-Moon mu; docs/models/pcr3bp.md); L1, L2 and L5 remain.
  const ParameterValues strong =
      values_of(entry, {{"preset", "earth-moon"}, {"drag", "external"}, {"c_h", "0.02"}});
  const CriticalPointsResult s = critical_points(entry, strong, b);
  ASSERT_EQ(s.points.size(), 3u) << s.summary.BriefReport();
  EXPECT_EQ(s.named("L1").damped_type, DampedPointType::kIndex1Saddle);
  EXPECT_EQ(s.named("L2").damped_type, DampedPointType::kIndex1Saddle);
  EXPECT_NO_THROW(s.named("L5"));
  EXPECT_THROW(s.named("L3"), std::invalid_argument);
  EXPECT_THROW(s.named("L4"), std::invalid_argument);
}

TEST(CriticalPoints, ClassifiesSpectraDirectly) {
  Matrix4 hessian = Matrix4::Identity();
  const Matrix4 J = symplectic_matrix();
  EXPECT_EQ(classify_hamiltonian_spectrum(J * hessian), CriticalPointType::kCenterCenter);
  hessian(0, 0) = -1;
  EXPECT_EQ(classify_hamiltonian_spectrum(J * hessian), CriticalPointType::kSaddleCenter);
  hessian(1, 1) = -1;
  EXPECT_EQ(classify_hamiltonian_spectrum(J * hessian), CriticalPointType::kSaddleSaddle);
  hessian(1, 1) = 0;
  EXPECT_EQ(classify_hamiltonian_spectrum(J * hessian), CriticalPointType::kDegenerate);
  EXPECT_EQ(classify_damped_spectrum(-Matrix4::Identity(), false), DampedPointType::kSink);
  EXPECT_EQ(classify_damped_spectrum(Matrix4::Identity(), false), DampedPointType::kSource);
  EXPECT_EQ(classify_damped_spectrum(J, false), DampedPointType::kNonHyperbolic);
  EXPECT_EQ(classify_damped_spectrum(J, true), DampedPointType::kConservative);
  EXPECT_EQ(to_string(CriticalPointType::kComplexSaddle), "complex saddle");
  EXPECT_EQ(to_string(DampedPointType::kIndex1Saddle), "index-1 saddle");
}

TEST(CriticalPoints, InvalidBoxAndOptionsAreRejected) {
  const auto system = make_two_dof_system(ShipRollPitch());
  try {
    critical_points(*system, box(1, -1, 0, 1));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("lower bounds"), std::string::npos) << e.what();
  }
  CriticalPointOptions options;
  options.grid_points = 0;
  EXPECT_THROW(critical_points(*system, box(-1, 1, -1, 1), options), std::invalid_argument);
  const CriticalPointsResult r = critical_points(*system, box(-2, 2, -1, 1.5));
  EXPECT_THROW(r.named("L1"), std::invalid_argument);
  EXPECT_EQ(r.summary.starts, 81);
  EXPECT_NE(r.summary.BriefReport().find("81 starts"), std::string::npos);
}

}  // namespace
}  // namespace escape
