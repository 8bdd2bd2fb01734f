// Study minimum_kick_ship: the smallest roll-pitch velocity kick at the upright ship that
// capsizes it (across saddle+ or saddle-, whichever needs less) in the damped nonlinear flow,
// against the damping: equal (c_1 = c_2 = c) and unequal (c_1 = c, c_2 = c / 5, roll damped
// more than pitch). The kick is (Xdot, Ydot) in the model's non-dimensional units at
// (X, Y) = (0, 0); each case's NLopt minimum is checked against a dense scan of threshold
// speeds and for its sharpness (kick_study.hpp). The two saddles are mirror images
// (X -> -X): their minima are equal, with mirrored directions.
//
// Output (out/minimum_kick_ship/): cases.csv, scan.csv, orbits.csv, grid.csv, meta.json
// (kick_study.hpp); sweep 0: equal damping, sweep 1: unequal. Plot:
// studies/plot/minimum_kick_ship.py
//
//   build/release/studies/drivers/study_minimum_kick_ship out/minimum_kick_ship

#include <vector>

#include "escape/core/format.hpp"
#include "kick_study.hpp"

namespace {

using namespace escape;
using namespace escape::studies;

constexpr const char* kStudy = "minimum_kick_ship";
constexpr double kPitchRatio = 0.2;  // c_2 / c_1 of the unequal sweep

std::vector<KickCase> cases() {
  std::vector<KickCase> list;
  for (int sweep = 0; sweep < 2; ++sweep) {
    for (const double c : {0.02, 0.05, 0.1, 0.2, 0.3, 0.5}) {
      KickCase k;
      k.sweep = sweep;
      k.parameter = c;
      k.model = "ship";
      k.overrides = {{"c_1", format_number(c)},
                     {"c_2", format_number(sweep == 0 ? c : kPitchRatio * c)}};
      k.saddles = {"saddle+", "saddle-"};
      k.start_equilibrium = "upright";
      k.grid = sweep == 0 && (c == 0.02 || c == 0.5);
      list.push_back(k);
    }
  }
  return list;
}

}  // namespace

int main(int argc, char** argv) {
  return run_kick_driver(
      argc, argv,
      {kStudy,
       "the smallest kick at the upright ship that capsizes it, against equal and "
       "unequal roll and pitch damping",
       cases(),
       {{{"parameter", "c_1"}, {"c_2", "c_1"}},
        {{"parameter", "c_1"}, {"c_2", "c_1 x " + format_number(kPitchRatio)}}},
       {"X", "Y"}});
}
