// escape transition: the linear transition tube / ellipsoid at energy h, its trace on a
// section and its projection onto positions, as JSON (default) or the trace as CSV, from the
// transit problem of any N with the same keys in every dimension: the trace a
// (2N-3)-ellipsoid in the 2N-2 free coordinates (the paper's ellipse for N = 2), the region of
// transition an N-dimensional ellipsoid or a cylinder over one (the paper's ellipse of
// transition or strip for N = 2).

#include <cmath>

#include "escape/cli/boundary_json.hpp"
#include "escape/cli/command.hpp"
#include "escape/cli/json.hpp"
#include "escape/cli/options.hpp"
#include "escape/cli/transition.hpp"
#include "escape/core/configuration_region.hpp"
#include "escape/core/critical_sphere.hpp"
#include "escape/core/hyper_ellipsoid.hpp"
#include "escape/core/linear_classifier.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/symplectic_normal_form.hpp"
#include "escape/manifolds/boundary_method.hpp"

namespace escape::cli {
namespace {

Json json_columns(const Eigen::MatrixXd& m) {
  Json out = Json::array();
  for (Eigen::Index k = 0; k < m.cols(); ++k) out.push_back(json_matrix(Eigen::VectorXd(m.col(k))));
  return out;
}

// A region of transition in positions: its shape, rank and ellipsoid (a cylinder's
// cross-section, in the coordinates of cross_section_basis).
Json json_region(const RegionOfTransition& region) {
  Json out = Json{{"shape", region.bounded() ? "ellipsoid" : "cylinder"}, {"rank", region.rank}};
  out.update(json_ellipsoid(region.ellipsoid));
  if (region.bounded()) return out;
  out["cross_section_basis"] = json_columns(region.range_basis);
  out["unbounded_directions"] = json_columns(region.null_basis);
  return out;
}

// The region at energy h from the region at unit energy (the linear geometry is homogeneous:
// lengths scale like sqrt(h)), so that an h tiny on the model's scale keeps every digit of the
// semi-axes, which at h itself would be subnormal numbers.
RegionOfTransition region_at(const Eigen::MatrixXd& hessian, const SaddleFunctionals& f, double h) {
  RegionOfTransition r = transit_region(hessian, f, 1.0);
  const double length = std::sqrt(h);
  r.W /= h;
  r.ellipsoid.shape /= h;
  r.ellipsoid.center *= length;
  r.ellipsoid.semi_axes *= length;
  return r;
}

// The projection of the boundary onto positions (displacements from the equilibrium); for a
// tube also the unstable tube's region and the positions of `points` states of the critical
// sphere {q1 = p1 = 0, H2 = h} (in 2 DOF the periodic orbit).
Json json_configuration(const TransitionSetup& setup, int points) {
  const Saddle& saddle = setup.problem.saddle();
  const Eigen::MatrixXd& hessian = saddle.linearization.hessian;
  const SaddleFunctionals f = saddle_functionals(saddle.normal_form);
  const double h = setup.energy();
  const int n = saddle.degrees_of_freedom();
  Json coordinates = Json::array();
  for (int i = 0; i < n; ++i) {
    coordinates.push_back("d" +
                          setup.model.entry->coordinate_names.at(static_cast<std::size_t>(i)));
  }
  Json out = Json{{"coordinates", coordinates}};
  out.update(json_region(region_at(hessian, f, h)));
  if (setup.problem.kind() == BoundaryKind::kTube) {
    out["unstable_region"] = json_region(region_at(hessian, {f.stable, f.unstable}, h));
    Json sphere = Json::array();
    for (const Eigen::VectorXd& dz : critical_sphere(hessian, f, h, points)) {
      sphere.push_back(json_matrix(Eigen::VectorXd(dz.head(n))));
    }
    out["critical_sphere"] = sphere;
  }
  return out;
}

}  // namespace

int run_transition(const CommandContext& context) {
  ModelArguments model;
  EnergyArguments energy;
  SectionArguments section;
  TraceOutputArguments output;
  if (!parse_command_line(context, {model_options(model), energy_options(energy),
                                    section_options(section), trace_output_options(output)})) {
    return kExitSuccess;  // --help printed
  }
  const TraceFormat format = output.format();
  validate_points(section.points);
  const TransitionSetup setup = setup_transition(model, energy, section);
  const TransitProblem& problem = setup.problem;
  warn_about_singularities(context.err, setup.model, setup.section_spec, problem);
  // The trace the boundary methods refer to, with --points samples.
  const ReferenceTrace trace = reference_trace(problem, section.points);
  const std::vector<Eigen::VectorXd>& points = trace.points;
  if (format == TraceFormat::kCsv) {
    if (trace.empty) context.err << "escape: note: empty trace: " << trace.reason << "\n";
    require_finite_points(points, setup.energy());
    write_points_csv(context.out, setup.free_names, points);
    return kExitSuccess;
  }
  Json out = transition_header_json(setup);
  out["trace"] = json_linear_trace(trace);
  Json sampled = Json::array();
  for (const Eigen::VectorXd& x : points) sampled.push_back(json_matrix(x));
  out["trace"]["points"] = sampled;
  out["configuration"] = json_configuration(setup, section.points);
  const SymplecticNormalForm& nf = problem.saddle().normal_form;
  out["lambda"] = nf.lambda;
  out["omega_p"] = nf.omegas.front();
  out["omegas"] = nf.omegas;
  out["coupled"] = nf.coupled;
  require_finite_output(out, setup.energy());
  write_json(context.out, out, output.style());
  return kExitSuccess;
}

}  // namespace escape::cli
