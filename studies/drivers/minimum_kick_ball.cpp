// Study minimum_kick_ball: the smallest speed at a point before the neck of the saddle
// surface, (x, y) = (-0.1, 0) m, that carries the ball across the saddle's neck to x > 0 in
// the damped nonlinear flow (internal damping c_d = 0.5 1/s), against the rotation rate omega
// of the surface: how gyroscopic forces change the cost of escape. The kick is the velocity
// (xdot, ydot) relative to the rotating surface [m/s]; each case's NLopt minimum is checked
// against a dense scan of threshold speeds and for its sharpness (kick_study.hpp).
//
// Output (out/minimum_kick_ball/): cases.csv, scan.csv, orbits.csv, grid.csv, meta.json
// (kick_study.hpp); one sweep: omega [rad/s]. Plot: studies/plot/minimum_kick_ball.py
//
//   build/release/studies/drivers/study_minimum_kick_ball out/minimum_kick_ball

#include <Eigen/Core>
#include <vector>

#include "escape/core/format.hpp"
#include "kick_study.hpp"

namespace {

using namespace escape;
using namespace escape::studies;

constexpr const char* kStudy = "minimum_kick_ball";
constexpr double kDamping = 0.5;  // c_d [1/s], internal
constexpr double kStartX = -0.1;  // m, on the neck axis before the saddle
// The escape decision's far section at twice the mirror image of the start (kick_study.hpp):
// on the rotating surface the neck coordinate depends on the velocity, and the fastest
// kicks of the scan would start beyond the mirror image's section.
constexpr double kFarSectionFactor = 2.0;

std::vector<KickCase> cases() {
  std::vector<KickCase> list;
  for (const double omega : {0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0}) {
    KickCase k;
    k.parameter = omega;
    k.model = "ball";
    k.overrides = {
        {"omega", format_number(omega)}, {"c_d", format_number(kDamping)}, {"damping", "internal"}};
    k.saddles = {"saddle"};
    k.start = Eigen::Vector2d(kStartX, 0.0);
    k.far_section_factor = kFarSectionFactor;
    k.grid = omega == 0.0 || omega == 2.0 || omega == 4.0;
    list.push_back(k);
  }
  return list;
}

}  // namespace

int main(int argc, char** argv) {
  return run_kick_driver(argc, argv,
                         {kStudy,
                          "the smallest kick before the neck of the rotating saddle surface that "
                          "escapes, against the rotation rate omega",
                          cases(),
                          {{{"parameter", "omega"}, {"unit", "rad/s"}, {"c_d", kDamping}}},
                          {"x", "y"}});
}
