// The Python module escape._escape: the library's catalogue and its linear and nonlinear
// transition computations on numpy arrays and plain dicts, and the commands of the
// command-line tool in-process (escape/__init__.py builds on both, checks the argument types
// and documents the calls).
//
// Errors: the library checks its inputs (linear_geometry_inputs.hpp and each method's
// options) and its exceptions arrive as pybind11 maps them: std::invalid_argument ->
// ValueError (bad input, the message names the value), other std::runtime_error ->
// RuntimeError (a computation that failed: EquilibriumError, SpectrumError, too few boundary
// points), escape::cli::UsageError -> escape.UsageError (a ValueError: a malformed command).
//
// Long computations run with the GIL released, and Ctrl-C stops them: for the call's
// duration SIGINT raises the library's cancellation flag (cancellation.hpp), which the
// library polls between rays, steps, orbits and evaluations, and the call ends in
// KeyboardInterrupt.

#include <pybind11/complex.h>
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <csignal>
#include <map>
#include <sstream>
#include <string>
#include <tuple>
#include <variant>
#include <vector>

#include "escape/cli/boundary_json.hpp"
#include "escape/cli/cli.hpp"
#include "escape/cli/command.hpp"
#include "escape/cli/transition.hpp"
#include "escape/core/cancellation.hpp"
#include "escape/core/format.hpp"
#include "escape/core/linear_geometry_inputs.hpp"
#include "escape/core/linear_section_trace.hpp"
#include "escape/core/model_plugin.hpp"
#include "escape/core/model_registry.hpp"
#include "escape/core/saddle.hpp"
#include "escape/core/section.hpp"
#include "escape/core/section_singularities.hpp"
#include "escape/core/version.hpp"
#include "escape/manifolds/boundary_limits.hpp"
#include "escape/manifolds/boundary_method.hpp"
#include "escape/manifolds/transit_boundary.hpp"
#include "escape/manifolds/transit_problem.hpp"

namespace py = pybind11;

namespace {

// --- Ctrl-C ---------------------------------------------------------------------------------

// Python's SIGINT handler only notes the signal for the interpreter loop, which does not run
// while a call holds no GIL; so for the call's duration SIGINT raises the cancellation flag
// instead. Installed on Python's main thread only (where Python handles signals) and only
// over a handler of Python's own (not over SIG_IGN or SIG_DFL); the previous handler comes
// back when the call ends. Construct and destroy with the GIL held.
class SigintCancels {
 public:
  SigintCancels() {
    const py::module_ threading = py::module_::import("threading");
    main_thread_ = threading.attr("current_thread")().is(threading.attr("main_thread")());
    if (!main_thread_) return;
    escape::clear_cancellation();
    struct sigaction current {};
    if (sigaction(SIGINT, nullptr, &current) != 0) return;
    if (!(current.sa_flags & SA_SIGINFO) &&
        (current.sa_handler == SIG_IGN || current.sa_handler == SIG_DFL)) {
      return;
    }
    struct sigaction cancel {};
    cancel.sa_handler = [](int) { escape::request_cancellation(); };
    sigemptyset(&cancel.sa_mask);
    installed_ = sigaction(SIGINT, &cancel, &previous_) == 0;
  }
  SigintCancels(const SigintCancels&) = delete;
  SigintCancels& operator=(const SigintCancels&) = delete;
  ~SigintCancels() { restore(); }

  void restore() {
    if (installed_) sigaction(SIGINT, &previous_, nullptr);
    installed_ = false;
  }
  bool main_thread() const { return main_thread_; }

 private:
  bool main_thread_ = false;
  bool installed_ = false;
  struct sigaction previous_ {};
};

// The interrupt of a cancelled call, in Python: on the main thread it is handed to Python's
// SIGINT handler (KeyboardInterrupt, or what the program installed with signal.signal); on
// another thread (cancelled by the main thread's interrupt) KeyboardInterrupt.
[[noreturn]] void raise_interrupt(SigintCancels& sigint) {
  sigint.restore();
  if (sigint.main_thread()) {
    escape::clear_cancellation();
#if PY_VERSION_HEX >= 0x030A0000
    PyErr_SetInterruptEx(SIGINT);
#else
    PyErr_SetInterrupt();
#endif
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  }
  PyErr_SetNone(PyExc_KeyboardInterrupt);
  throw py::error_already_set();
}

// work() with the GIL released and Ctrl-C turned into KeyboardInterrupt. An interrupt that
// arrives after the library's last poll still interrupts; any exception of a call that was
// interrupted is the interrupt (a library loop may have wrapped the Cancelled it threw).
template <class Work>
auto interruptible(Work&& work) -> decltype(work()) {
  SigintCancels sigint;
  try {
    py::gil_scoped_release release;
    auto result = work();
    escape::throw_if_cancelled();
    return result;
  } catch (const py::error_already_set&) {
    throw;
  } catch (...) {
    if (escape::cancellation_requested()) raise_interrupt(sigint);
    throw;
  }
}

// --- arguments ------------------------------------------------------------------------------

using Overrides = std::map<std::string, std::string>;

// Parameter values given in Python (numbers or strings) as the catalogue's text overrides
// (escape/__init__.py has checked the types).
Overrides overrides_of(const py::dict& parameters) {
  Overrides out;
  for (const auto& [key, value] : parameters) {
    out[py::str(key)] = py::isinstance<py::str>(value) ? value.cast<std::string>()
                                                       : std::string(py::str(py::repr(value)));
  }
  return out;
}

py::object value_of(const escape::ParameterValue& value) {
  return std::visit([](const auto& v) { return py::cast(v); }, value);
}

py::dict parameters_dict(const escape::ParameterValues& values) {
  py::dict out;
  for (const auto& [name, value] : values.entries()) out[py::str(name)] = value_of(value);
  return out;
}

// The model, its resolved parameters and the named equilibrium (the first when empty).
struct Selection {
  const escape::ModelEntry* entry;
  escape::ParameterValues values;
  escape::NamedEquilibrium equilibrium;
};

Selection select(const std::string& model, const py::dict& parameters,
                 const std::string& equilibrium) {
  const escape::ModelEntry& entry = escape::find_model(model);
  escape::ParameterValues values = entry.resolve(overrides_of(parameters));
  std::string name = equilibrium;
  if (name.empty()) {
    const auto all = entry.equilibria(values);
    if (all.empty()) throw std::invalid_argument("model '" + model + "' has no named equilibria");
    name = all.front().name;
  }
  escape::NamedEquilibrium e = escape::find_equilibrium(entry, values, name);
  return {&entry, std::move(values), std::move(e)};
}

// --- the native functions -------------------------------------------------------------------

py::list models() {
  py::list out;
  for (const escape::ModelEntry& entry : escape::model_registry()) {
    py::list parameters;
    for (const escape::ParameterSpec& spec : entry.parameters) {
      py::dict p;
      p["name"] = spec.name;
      p["default"] = value_of(spec.default_value);
      p["unit"] = spec.unit;
      p["description"] = spec.description;
      if (spec.is_choice()) p["choices"] = spec.choices;
      parameters.append(p);
    }
    py::dict m;
    m["name"] = entry.name;
    m["summary"] = entry.summary;
    m["degrees_of_freedom"] = entry.degrees_of_freedom;
    m["coordinates"] = entry.coordinate_names;
    m["parameters"] = parameters;
    m["origin"] = entry.origin();
    out.append(m);
  }
  return out;
}

py::list load_plugin(const std::string& path) {
  return py::cast(escape::load_model_plugin(path).models);
}

py::list equilibria(const std::string& model, const py::dict& parameters) {
  const escape::ModelEntry& entry = escape::find_model(model);
  py::list out;
  for (const auto& e : entry.equilibria(entry.resolve(overrides_of(parameters)))) {
    py::dict d;
    d["name"] = e.name;
    d["description"] = e.description;
    d["exists"] = e.exists;
    d["guess"] = e.guess;
    if (!e.exists) d["absent_reason"] = e.absent_reason;
    out.append(d);
  }
  return out;
}

// The spectrum of A = M + D at the saddle, with the keys of `escape linearize`'s `damped`
// (the vectors as arrays, the foci as complex numbers).
py::dict damped_dict(const escape::DampedSpectrum& d) {
  py::dict out;
  out["type"] = d.description;
  out["saddle"] = d.saddle;
  out["damped"] = d.damped;
  out["beta1"] = d.beta1;
  out["beta2"] = d.beta2;
  out["stable_real"] = d.stable_real;
  out["foci"] = d.foci;
  out["description"] = d.description;
  out["unstable_left"] = d.unstable_left;
  out["stable_left"] = d.stable_left;
  out["unstable"] = d.unstable;
  out["stable"] = d.stable;
  return out;
}

// Equilibrium, linearization and symplectic normal form, in any number of degrees of freedom.
py::dict linearize(const std::string& model, const py::dict& parameters,
                   const std::string& equilibrium) {
  const Selection s = select(model, parameters, equilibrium);
  const auto system = s.entry->make_system(s.values);
  const escape::Saddle saddle =
      interruptible([&] { return escape::analyze_saddle(*system, s.equilibrium.guess); });
  const escape::SymplecticNormalForm& nf = saddle.normal_form;
  py::dict out;
  out["model"] = model;
  out["parameters"] = parameters_dict(s.values);
  out["equilibrium"] = s.equilibrium.name;
  out["coordinates"] = s.entry->coordinate_names;
  out["state"] = saddle.state();
  out["residual"] = saddle.equilibrium.summary.final_residual;
  out["hessian"] = saddle.linearization.hessian;
  out["M"] = saddle.linearization.M;
  out["D"] = saddle.linearization.D;
  out["A"] = saddle.linearization.A;
  out["lambda"] = nf.lambda;
  out["omegas"] = nf.omegas;
  out["krein_signs"] = nf.krein_signs;
  out["C"] = nf.C;
  out["Lambda"] = nf.Lambda;
  out["Delta"] = nf.Delta;
  out["eigenvalues_M"] = Eigen::VectorXcd(nf.eigenvalues_M);
  out["coupling"] = Eigen::VectorXd(nf.coupling.tail(nf.coupling.size() - 1));
  out["coupled"] = nf.coupled;
  out["symplectic_error"] = nf.symplectic_error;
  out["normal_form_error"] = nf.normal_form_error;
  out["damped"] = damped_dict(nf.damped);
  out["conservative"] = system->is_conservative();
  return out;
}

// The linear trace of the transition tube / ellipsoid on a section, in any number of degrees
// of freedom: a (2N-3)-ellipsoid in the 2N-2 free coordinates. The library checks the
// energy (first, as `escape transition` does), the point count and the trace's finiteness.
// A RuntimeWarning for each singular point of the model near the trace (as the tool warns).
void warn_about_singularities(const escape::ModelEntry& model,
                              const escape::ParameterValues& values, const std::string& section,
                              const std::vector<Eigen::VectorXd>& trace_states) {
  for (const escape::SingularityNearSection& near :
       escape::singularities_near_section(model, values, section, trace_states)) {
    PyErr_WarnEx(PyExc_RuntimeWarning, near.message.c_str(), 1);
  }
}

// The transit problem of a selection (make_transit_problem: on a 2-DOF model the paper's
// section plane, on any other the section {q_f = q_f* + d}); warns about singularities near
// the section's linear trace.
escape::TransitProblem transit_problem(const Selection& s, double energy,
                                       const std::string& section) {
  escape::TransitProblem problem = interruptible([&] {
    return escape::make_transit_problem(*s.entry, s.values, s.equilibrium.name, section, energy);
  });
  // On the linear trace, where `escape transition` and `escape boundary` look.
  const std::vector<Eigen::VectorXd> states = escape::cli::linear_trace_states(problem);
  if (!states.empty()) warn_about_singularities(*s.entry, s.values, section, states);
  return problem;
}

py::dict transition(const std::string& model, const py::dict& parameters,
                    const std::string& equilibrium, double energy, const std::string& section,
                    int points) {
  escape::require_energy_above_saddle(energy);
  escape::require_sample_count(points);
  const Selection s = select(model, parameters, equilibrium);
  // The problem of `escape transition` and the trace it prints: the one the boundary methods
  // refer to (the free coordinates' names from the general trace).
  const escape::TransitProblem problem = transit_problem(s, energy, section);
  const escape::ReferenceTrace trace = escape::reference_trace(problem, points);
  const Eigen::VectorXd state = problem.saddle_state();
  py::dict out;
  out["kind"] = escape::to_string(problem.kind());
  out["state"] = state;
  std::vector<std::string> free;
  for (const int i : problem.linear_trace().free) {
    free.push_back("d" + s.entry->coordinate_names.at(i));
  }
  out["free_coordinates"] = free;
  out["displacement"] = problem.displacement();
  out["empty"] = trace.empty;
  if (trace.empty) {
    out["reason"] = trace.reason;
    return out;
  }
  out["center"] = trace.ellipsoid.center;
  out["semi_axes"] = trace.ellipsoid.semi_axes;
  out["axes"] = trace.ellipsoid.axes;
  out["shape"] = trace.ellipsoid.shape;
  out["volume"] = trace.ellipsoid.volume();
  Eigen::MatrixXd sampled(static_cast<Eigen::Index>(trace.points.size()),
                          trace.ellipsoid.dimension());
  for (std::size_t k = 0; k < trace.points.size(); ++k) {
    sampled.row(static_cast<Eigen::Index>(k)) = trace.points[k].transpose();
  }
  out["points"] = sampled;
  return out;
}

// The boundary of `method` with the options of `escape boundary` (boundary_method.hpp picks
// the kernel the problem has; the manifold starts from its default surface).
escape::TransitBoundary boundary_of(const escape::TransitProblem& problem,
                                    escape::BoundaryMethod which, int rays, int threads,
                                    double tol) {
  escape::BoundaryMethodOptions options;
  options.rays = rays;
  options.tolerance = tol;
  options.threads = threads;
  // A RuntimeError (as `escape boundary` exits 1) when too few points were found.
  return interruptible([&] { return escape::compute_boundary(problem, which, options); });
}

// The nonlinear (or linear) boundary of transit orbits on a section of a model of any number
// of degrees of freedom, with the options of `escape boundary` (rays 128, tol 1e-10, threads
// 0 = all hardware threads), as the JSON of `escape boundary` has it (boundary_json.hpp:
// points, summary, the method's object, failed_rays, linear_trace) plus method,
// degrees_of_freedom and message.
py::object boundary(const std::string& model, const py::dict& parameters,
                    const std::string& equilibrium, double energy, const std::string& section,
                    const std::string& method, int rays, int threads, double tol) {
  escape::require_energy_above_saddle(energy);
  escape::require_sample_count(rays, "rays");  // a million rays at most, as trace points
  const Selection s = select(model, parameters, equilibrium);
  const escape::BoundaryMethod which = escape::parse_boundary_method(method);
  if (which == escape::BoundaryMethod::kBisection || which == escape::BoundaryMethod::kManifold) {
    if (const std::string error = escape::boundary_tolerance_error(tol, "tol"); !error.empty()) {
      throw std::invalid_argument(error);
    }
  }
  escape::cli::Json out = {{"method", escape::to_string(which)},
                           {"degrees_of_freedom", s.entry->degrees_of_freedom}};
  const escape::TransitProblem problem = transit_problem(s, energy, section);
  const escape::TransitBoundary b = boundary_of(problem, which, rays, threads, tol);
  escape::cli::add_boundary_points(b, &out);
  out["linear_trace"] = escape::cli::json_linear_trace(escape::reference_trace(problem));
  out["message"] = b.message;
  return py::module_::import("json").attr("loads")(out.dump());
}

// One command of the tool in-process: (exit code, standard output, standard error). Its
// exceptions reach Python (UsageError, ValueError, RuntimeError, KeyboardInterrupt) instead
// of becoming exit codes; exit code 1 without an exception is a result that is incomplete.
std::tuple<int, std::string, std::string> run_command(const std::string& name,
                                                      const std::vector<std::string>& args) {
  const escape::cli::Command& command = escape::cli::find_command(name);
  std::ostringstream out, err;
  const int code = interruptible([&] {
    return command.run(escape::cli::CommandContext{command, args, out, err});
  });
  return {code, out.str(), err.str()};
}

// The whole command line in-process, as the tool runs it (--plugin, --output, help):
// (exit code, standard output, standard error); errors are exit codes, as in a shell.
std::tuple<int, std::string, std::string> run_cli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int code = interruptible([&] { return escape::cli::run(args, out, err); });
  return {code, out.str(), err.str()};
}

}  // namespace

PYBIND11_MODULE(_escape, m) {
  m.doc() = "escape: transition and escape across index-1 saddles (C++ core)";
  py::register_exception<escape::cli::UsageError>(m, "UsageError", PyExc_ValueError).doc() =
      "A malformed command for escape.command (the tool's exit code 2).";
  m.def("models", &models, "The model catalogue (built-in and loaded plugins) as dicts.");
  m.def("load_plugin", &load_plugin, py::arg("path"),
        "Loads a model plugin (escape_add_model); returns the names of the models it added.");
  m.def("equilibria", &equilibria, py::arg("model"), py::arg("parameters"),
        "The model's named equilibria with their guesses.");
  m.def("linearize", &linearize, py::arg("model"), py::arg("parameters"), py::arg("equilibrium"),
        "Equilibrium, linearization and N-DOF symplectic normal form of a saddle.");
  m.def("transition", &transition, py::arg("model"), py::arg("parameters"), py::arg("equilibrium"),
        py::arg("energy"), py::arg("section"), py::arg("points"),
        "The linear transition tube / ellipsoid's trace on a section (any N).");
  m.def("boundary", &boundary, py::arg("model"), py::arg("parameters"), py::arg("equilibrium"),
        py::arg("energy"), py::arg("section"), py::arg("method"), py::arg("rays"),
        py::arg("threads"), py::arg("tol"),
        "The boundary of transit orbits on a section (any N), as escape boundary's JSON.");
  m.def("run_command", &run_command, py::arg("name"), py::arg("args"),
        "Runs one command of the escape tool in-process: (exit code, stdout, stderr).");
  m.def("run_cli", &run_cli, py::arg("args"),
        "Runs the escape command line in-process: (exit code, stdout, stderr).");
  m.attr("version") = ESCAPE_VERSION_STRING;
}
