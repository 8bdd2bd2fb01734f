// Study minimum_kick_arch: the smallest transverse-velocity kick at the unbuckled well W1 of
// the clamped shallow arch that snaps it through (across S1 or S2, whichever needs less) in
// the damped nonlinear flow, against the damping c_d (symmetric arch) and against the
// antisymmetric imperfection gamma_2 (at c_d = 5 N s/m^2). The kick is a modal velocity
// (Xdot, Ydot) [m/s] at the well bottom; each case's NLopt minimum is checked against a
// dense scan of threshold speeds and for its sharpness (kick_study.hpp).
//
// Output (out/minimum_kick_arch/): cases.csv, scan.csv, orbits.csv, grid.csv, meta.json
// (kick_study.hpp); sweep 0: c_d, sweep 1: gamma_2. Plot: studies/plot/minimum_kick_arch.py
//
//   build/release/studies/drivers/study_minimum_kick_arch out/minimum_kick_arch

#include <vector>

#include "escape/core/format.hpp"
#include "kick_study.hpp"

namespace {

using namespace escape;
using namespace escape::studies;

constexpr const char* kStudy = "minimum_kick_arch";
constexpr double kImperfectDamping = 5.0;  // N s/m^2, the gamma_2 sweep's c_d

std::vector<KickCase> cases() {
  std::vector<KickCase> list;
  const auto add = [&](int sweep, double parameter, double c_d, double gamma_2, bool grid) {
    KickCase k;
    k.sweep = sweep;
    k.parameter = parameter;
    k.model = "arch";
    k.overrides = {{"c_d", format_number(c_d)}, {"gamma_2", format_number(gamma_2)}};
    k.saddles = {"S1", "S2"};
    k.start_equilibrium = "W1";
    k.grid = grid;
    list.push_back(k);
  };
  for (const double c_d : {0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 40.0}) {
    add(0, c_d, c_d, 0.0, c_d == 0.5);
  }
  for (const double gamma_2 : {0.0, 1e-5, 2e-5, 3e-5, 4e-5, 5e-5}) {
    add(1, gamma_2, kImperfectDamping, gamma_2, gamma_2 == 5e-5);
  }
  return list;
}

}  // namespace

int main(int argc, char** argv) {
  return run_kick_driver(argc, argv,
                         {kStudy,
                          "the smallest kick at the arch's well W1 that snaps it through, against "
                          "the damping and the imperfection gamma_2",
                          cases(),
                          {{{"parameter", "c_d"}, {"unit", "N s/m^2"}, {"gamma_2", 0.0}},
                           {{"parameter", "gamma_2"}, {"unit", "m"}, {"c_d", kImperfectDamping}}},
                          {"X", "Y"}});
}
