// Study: the example saddle surface (Zhong & Ross, section 3.1, figure "B_surface").
//
// Problem. A ball rolls without slipping (or a particle slides) on the surface
//   z = H(x, y) = (k1 x^2 + k2 y^2) / 2,   k1 = -5.91 1/m, k2 = 3.94 1/m (defaults),
// which is a saddle: it curves down along x (k1 < 0, the neck through which the ball
// escapes from one side to the other) and up along y (k2 > 0). This study samples the
// surface on the square x, y in [-0.3, 0.3] m with a 60 x 60 grid, for the figure
// "The graph of the example saddle surface considered" (contours projected on the bottom
// plane, z scaled by 2 relative to x and y).
//
// The surface is evaluated by the library's model (escape::BallOnSurface::surface_height)
// with the parameters resolved from the model registry (defaults, plus any overrides given
// as NAME=VALUE), so the figure always shows the surface the dynamics use.
//
// Output (directory given as the first argument, default out/saddle_surface):
//   surface.csv  columns x, y, z, one row per grid point (x varies slowest)
//   meta.json    parameters, grid, git revision, wall time
//
// Usage: study_saddle_surface [OUTPUT_DIR] [NAME=VALUE ...]

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <map>
#include <string>

#include "escape/core/model_registry.hpp"
#include "escape/core/models/ball_on_surface.hpp"
#include "escape/core/parameters.hpp"
#include "study_output.hpp"

namespace {

constexpr double kHalfWidth = 0.3;  // m
constexpr int kGridPoints = 60;     // per axis

void print_usage(std::ostream& out) {
  out << "usage: study_saddle_surface [OUTPUT_DIR] [NAME=VALUE ...]\n"
         "Samples the saddle surface z = (k1 x^2 + k2 y^2)/2 of the ball model on a "
      << kGridPoints << " x " << kGridPoints << " grid, x, y in [" << -kHalfWidth << ", "
      << kHalfWidth
      << "],\nand writes OUTPUT_DIR/surface.csv and OUTPUT_DIR/meta.json (default OUTPUT_DIR: "
         "out/saddle_surface).\nNAME=VALUE overrides a parameter of the ball model, e.g. "
         "k1=-4.\n";
}

int run(int argc, char** argv) {
  std::string directory = "out/saddle_surface";
  std::map<std::string, std::string> overrides;
  bool have_directory = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      print_usage(std::cout);
      return EXIT_SUCCESS;
    }
    if (const auto eq = arg.find('='); eq != std::string::npos && eq > 0) {
      overrides[arg.substr(0, eq)] = arg.substr(eq + 1);
    } else if (!have_directory && !arg.empty() && arg[0] != '-') {
      directory = arg;
      have_directory = true;
    } else {
      std::cerr << "study_saddle_surface: unexpected argument '" << arg << "'\n";
      print_usage(std::cerr);
      return 2;
    }
  }

  const escape::ModelEntry& entry = escape::find_model("ball");
  const escape::ParameterValues values =
      escape::resolve_parameters(entry.name, entry.parameters, overrides);
  const escape::BallOnSurface model(escape::parameters_from<escape::BallOnSurface>(values));

  escape::studies::StudyOutput out("saddle_surface", directory);
  auto csv = out.csv("surface.csv", {"x", "y", "z"});
  const double step = 2.0 * kHalfWidth / (kGridPoints - 1);
  double z_min = 0.0;
  double z_max = 0.0;
  for (int i = 0; i < kGridPoints; ++i) {
    for (int j = 0; j < kGridPoints; ++j) {
      const escape::Vector2T<double> q(-kHalfWidth + i * step, -kHalfWidth + j * step);
      const double z = model.surface_height(q);
      z_min = std::min(z_min, z);
      z_max = std::max(z_max, z);
      csv.row({q[0], q[1], z});
    }
  }

  auto& meta = out.meta();
  meta["description"] = "saddle surface z = (k1 x^2 + k2 y^2)/2 of the ball model";
  meta["model"] = entry.name;
  meta["parameters"] = escape::studies::to_json(values);
  meta["grid"] = {{"x_min", -kHalfWidth}, {"x_max", kHalfWidth}, {"nx", kGridPoints},
                  {"y_min", -kHalfWidth}, {"y_max", kHalfWidth}, {"ny", kGridPoints},
                  {"order", "x slowest"}, {"unit", "m"}};
  meta["z_range"] = {z_min, z_max};
  const auto meta_path = out.write_meta();
  std::cout << "saddle_surface: wrote " << csv.rows() << " grid points to " << csv.path().string()
            << " and " << meta_path.string() << " in " << out.elapsed_seconds() << " s\n";
  return EXIT_SUCCESS;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "study_saddle_surface: " << e.what() << '\n';
    return EXIT_FAILURE;
  }
}
