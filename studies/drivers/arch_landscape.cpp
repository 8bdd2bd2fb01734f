// Study: the potential landscape of the shallow arch (Zhong & Ross, section 4.2, figure
// "contours_of_arch": contours of U(X, Y), (a) the symmetric arch gamma_1 = gamma_2 = 0,
// (b) with small imperfections in both modes).
//
// Problem. The two-mode Galerkin model of the clamped-clamped arch (escape::ShallowArch,
// defaults of docs/models/arch.md: steel strip 300 x 10 x 1 mm under N_T = 220 N) has the
// potential
//   U = -K1 g1 X - K2 g2 Y + K1 X^2/2 + K2 Y^2/2 - N_T (G1 X^2 + G2 Y^2)/2 - ...
// with five equilibria: the wells W1, W2 (center x center), the saddles S1, S2
// (saddle x center) and the hilltop H (saddle x saddle). This study samples U on a grid
// of (X, Y) for both cases and finds the five equilibria (escape::arch_equilibria, refined
// by Ceres), with their type from the spectrum of the linearization.
//
// Output (directory = first argument, default out/arch_landscape), per case
// <case> = symmetric | imperfect:
//   <case>_potential.csv  X, Y, U (X varies slowest; X, Y in m, U in J)
//   equilibria.csv        case (0 symmetric, 1 imperfect), point (0 W1, 1 W2, 2 S1, 3 S2,
//                         4 H), X, Y, U, type (0 saddle x center, 1 center x center,
//                         2 saddle x saddle, 3 other)
//   meta.json             parameters of both cases, grid, the equilibria by name, wall time
//
// Usage: study_arch_landscape [OUTPUT_DIR] [NAME=VALUE ...]

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "escape/core/critical_points.hpp"
#include "escape/core/equilibrium.hpp"
#include "escape/core/format.hpp"
#include "escape/core/linearization.hpp"
#include "escape/core/model_system.hpp"
#include "escape/core/models/arch.hpp"
#include "linear_ball.hpp"

namespace {

using namespace escape;
using namespace escape::studies;

const std::string kStudy = "arch_landscape";
const std::vector<std::string> kNames = {"W1", "W2", "S1", "S2", "H"};

double type_code(CriticalPointType type) {
  switch (type) {
    case CriticalPointType::kSaddleCenter:
      return 0;
    case CriticalPointType::kCenterCenter:
      return 1;
    case CriticalPointType::kSaddleSaddle:
      return 2;
    default:
      return 3;
  }
}

nlohmann::json run_case(StudyOutput& out, CsvWriter& equilibria, int index, const std::string& name,
                        const ArchParameters& parameters, const StudyArgs& args) {
  const ShallowArch arch(parameters);
  const std::unique_ptr<DynamicalSystem> system = make_system(arch);
  const int nx = int(args["nx"]), ny = int(args["ny"]);
  const double x_max = args["X_max"], y_max = args["Y_max"];
  if (nx < 2 || ny < 2 || !(x_max > 0) || !(y_max > 0)) {
    throw std::invalid_argument("arch_landscape: need nx, ny >= 2 and X_max, Y_max > 0, got nx = " +
                                format_number(nx) + ", ny = " + format_number(ny));
  }
  auto grid = out.csv(name + "_potential.csv", {"X", "Y", "U"});
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const Vector2T<double> q(-x_max + 2 * x_max * i / (nx - 1),
                               -y_max + 2 * y_max * j / (ny - 1));
      grid.row({q[0], q[1], arch.potential(q)});
    }
  }
  nlohmann::json points = nlohmann::json::object();
  for (const ArchEquilibrium& e : arch_equilibria(parameters)) {
    const Equilibrium eq = solve_equilibrium(*system, Eigen::VectorXd(e.state));
    const CriticalPointType type =
        classify_hamiltonian_spectrum(Matrix4(linearize(*system, eq.state).M));
    const Vector2T<double> q(eq.state[0], eq.state[1]);
    double code = 0;
    for (std::size_t k = 0; k < kNames.size(); ++k) {
      if (kNames[k] == e.name) code = double(k);
    }
    equilibria.row({double(index), code, q[0], q[1], arch.potential(q), type_code(type)});
    points[e.name] = {{"X", q[0]},
                      {"Y", q[1]},
                      {"U", arch.potential(q)},
                      {"type", to_string(type)},
                      {"residual", eq.summary.final_residual}};
  }
  return {{"parameters", to_json(parameter_values<ShallowArch>(parameters))},
          {"equilibria", points}};
}

void run(const StudyArgs& args) {
  StudyOutput out(kStudy, args.directory);
  auto equilibria = out.csv("equilibria.csv", {"case", "point", "X", "Y", "U", "type"});
  ArchParameters symmetric;
  ArchParameters imperfect;
  imperfect.gamma_1 = args["gamma_1"];
  imperfect.gamma_2 = args["gamma_2"];
  auto& meta = out.meta();
  meta["description"] = "potential U(X, Y) of the two-mode shallow arch with its equilibria";
  meta["model"] = "arch";
  meta["cases"] = {{"symmetric", run_case(out, equilibria, 0, "symmetric", symmetric, args)},
                   {"imperfect", run_case(out, equilibria, 1, "imperfect", imperfect, args)}};
  meta["grid"] = {{"X_max", args["X_max"]}, {"nx", int(args["nx"])}, {"Y_max", args["Y_max"]},
                  {"ny", int(args["ny"])},  {"order", "X slowest"},  {"unit", "m"}};
  const auto meta_path = out.write_meta();
  std::cout << kStudy << ": wrote " << equilibria.rows()
            << " equilibria and the potential grids to " << out.directory().string() << " ("
            << meta_path.filename().string() << ") in " << out.elapsed_seconds() << " s\n";
}

}  // namespace

int main(int argc, char** argv) {
  return run_driver(argc, argv, kStudy,
                    "Contours of the shallow arch's potential U(X, Y), symmetric and with "
                    "imperfections gamma_1, gamma_2 [m],\nwith the equilibria W1, W2, S1, S2, H.",
                    {{"gamma_1", 5e-5},
                     {"gamma_2", 2e-5},
                     {"X_max", 1.2e-3},
                     {"Y_max", 6e-4},
                     {"nx", 121},
                     {"ny", 81}},
                    run);
}
