// Study: the paper's two schematic figures, drawn from the models' own numbers.
//   - The inertial frame N (X, Y) and the rotating frame R (x, y) of the ball on the rotating
//     saddle surface (Zhong & Ross, section 4.1.1, "Inertial and rotating frames"): the
//     surface height z = H(x, y) of the model `ball` on a grid in R, and its rotation rate.
//   - The rotating frame of the PCR3BP (section 4.3, "Inertial and rotating frames in the
//     restricted three-body problem"): the primaries, the Lagrange points L1..L5 solved by
//     the library from the model `pcr3bp`, and the zero-velocity curves at the energies of
//     L1 and L2 (the effective potential U = H at zero rotating-frame velocity).
//
// Output (directory = first argument, default out/frames):
//   surface.csv    x, y, z: the ball's surface over the square |x|, |y| <= half_width (m)
//   lagrange.csv   point (1..5), x, y, energy H(L_i), is_saddle (1 for an index-1 saddle)
//   potential.csv  x, y, U: the effective potential on a grid of the rotating frame
//   meta.json      the parameters of both models, the rotation rates, the Lagrange points
//
// Usage: study_frames [OUTPUT_DIR]

#include <cmath>
#include <iostream>
#include <string>

#include "escape/core/equilibrium.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/ball_on_surface.hpp"
#include "escape/core/models/pcr3bp.hpp"
#include "escape/core/saddle.hpp"
#include "study_output.hpp"

namespace {

using namespace escape;
using namespace escape::studies;

void write_surface(StudyOutput& out) {
  const ModelEntry& entry = find_model("ball");
  const ParameterValues values = entry.resolve({{"omega", "1"}});
  const BallOnSurface ball(parameters_from<BallOnSurface>(values));
  const double half_width = 0.4;
  const int n = 41;
  auto csv = out.csv("surface.csv", {"x", "y", "z"});
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const Vector2T<double> q(-half_width + 2.0 * half_width * i / (n - 1),
                               -half_width + 2.0 * half_width * j / (n - 1));
      csv.row({q[0], q[1], ball.surface_height(q)});
    }
  }
  out.meta()["ball"] = {{"parameters", to_json(values)},
                        {"omega", values.real("omega")},
                        {"half_width", half_width},
                        {"grid", n}};
}

void write_three_body(StudyOutput& out) {
  const ModelEntry& entry = find_model("pcr3bp");
  const ParameterValues values = entry.resolve({{"preset", "earth-moon"}});
  const std::unique_ptr<DynamicalSystem> system = entry.make_system(values);
  const double mu = values.real("mu");
  auto csv = out.csv("lagrange.csv", {"point", "x", "y", "energy", "is_saddle"});
  nlohmann::json points = nlohmann::json::array();
  for (int i = 1; i <= 5; ++i) {
    std::string name = "L";  // (GCC 12 warns falsely of overlap on "L" + std::string)
    name += format_number(i);
    const NamedEquilibrium guess = find_equilibrium(entry, values, name);
    const Equilibrium e = solve_equilibrium(*system, guess.guess);
    const double energy = system->hamiltonian(e.state);
    bool saddle = true;
    try {
      analyze_saddle(*system, e.state);
    } catch (const std::exception&) {
      saddle = false;  // L4, L5: centre x centre
    }
    csv.row({static_cast<double>(i), e.state[0], e.state[1], energy, saddle ? 1.0 : 0.0});
    points.push_back({{"name", name},
                      {"x", e.state[0]},
                      {"y", e.state[1]},
                      {"energy", energy},
                      {"index_1_saddle", saddle},
                      {"residual", e.summary.final_residual}});
  }
  // U = H at zero velocity in the rotating frame: p = (-y, x).
  const int n = 241;
  const double extent = 1.6;
  auto grid = out.csv("potential.csv", {"x", "y", "U"});
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double x = -extent + 2.0 * extent * i / (n - 1);
      const double y = -extent + 2.0 * extent * j / (n - 1);
      // No node is within the collision distance of a primary (the spacing is 1/75).
      grid.row({x, y, system->hamiltonian(Eigen::Vector4d(x, y, -y, x))});
    }
  }
  out.meta()["three_body"] = {{"parameters", to_json(values)},
                              {"primaries",
                               {{{"name", "m1"}, {"mass", 1.0 - mu}, {"x", -mu}},
                                {{"name", "m2"}, {"mass", mu}, {"x", 1.0 - mu}}}},
                              {"lagrange_points", points},
                              {"grid", n},
                              {"extent", extent}};
}

}  // namespace

int main(int argc, char** argv) {
  try {
    StudyOutput out("frames", argc > 1 ? argv[1] : "out/frames");
    write_surface(out);
    write_three_body(out);
    std::cout << "frames: wrote " << out.write_meta().string() << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "study_frames: " << e.what() << "\n";
    return 1;
  }
}
