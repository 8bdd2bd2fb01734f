#include "linear_ball.hpp"

#include <cmath>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <numbers>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>
#include <utility>

#include "escape/core/dynamical_system.hpp"
#include "escape/core/format.hpp"
#include "escape/core/mcgehee.hpp"
#include "escape/core/model_system.hpp"

namespace escape::studies {

LinearTransitionBoundary BallCase::boundary(TubeBranch branch) const {
  return LinearTransitionBoundary(linearization, normal_form, energy, branch);
}

LinearOutcome BallCase::classify(const State& dz) const {
  return LinearClassifier(normal_form).classify(dz);
}

BallCase make_ball_case(std::string name, double omega, double c_d, double energy, double inertia) {
  BallCase ball;
  ball.name = std::move(name);
  ball.parameters.omega = omega;
  ball.parameters.c_d = c_d;
  ball.parameters.I = inertia;
  ball.parameters.damping = BallDamping::kInternal;
  validate_parameters<BallOnSurface>(ball.parameters);
  const auto system = make_two_dof_system(BallOnSurface(ball.parameters));
  ball.linearization = linearize(*system, State::Zero());
  ball.normal_form = compute_normal_form(ball.linearization);
  ball.energy = energy;
  if (!(energy > 0.0)) throw std::invalid_argument("make_ball_case: the energy h must be > 0");
  return ball;
}

nlohmann::json to_json(const BallParameters& p) {
  nlohmann::json out = to_json(parameter_values<BallOnSurface>(p));
  out["c_h"] = p.c_d / p.I;  // the paper's damping per unit inertia
  return out;
}

nlohmann::json to_json(const State& z) {
  return {z[0], z[1], z[2], z[3]};
}

nlohmann::json to_json(const Matrix4& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < 4; ++i) rows.push_back({m(i, 0), m(i, 1), m(i, 2), m(i, 3)});
  return rows;
}

BallCasePair make_ball_cases(const StudyArgs& args) {
  const double omega = args.values.count("omega") != 0 ? args["omega"] : 0.0;
  return {make_ball_case("conservative", omega, 0.0, args["h"], args["I"]),
          make_ball_case("dissipative", omega, args["c_d"], args["h"], args["I"])};
}

nlohmann::json describe(const BallCase& ball) {
  const SaddleNormalForm& nf = ball.normal_form;
  nlohmann::json eigenvalues = nlohmann::json::array();
  for (const auto& e : nf.damped.eigenvalues) eigenvalues.push_back({e.real(), e.imag()});
  return {{"name", ball.name},
          {"parameters", to_json(ball.parameters)},
          {"energy_h", ball.energy},
          {"energy_h_paper", ball.energy / ball.parameters.I},
          {"energy_note", "h is the model's H2 (canonical p); the paper's re-scaled h is h / I"},
          {"lambda", nf.lambda},
          {"omega_p", nf.omega_p},
          {"damped_type", to_string(nf.damped.type)},
          {"beta1", nf.damped.beta1},
          {"beta2", nf.damped.beta2},
          {"delta", nf.damped.delta},
          {"omega_d", nf.damped.omega_d},
          {"damped_eigenvalues", eigenvalues},
          {"coupled", nf.coupled},
          {"coupling_size", nf.coupling_size},
          {"C", to_json(nf.C)},
          {"Delta", to_json(nf.Delta)},
          {"unstable_functional_k1", to_json(nf.damped.unstable_left)},
          {"stable_functional_k2", to_json(nf.damped.stable_left)}};
}

State normal_state(const BallCase& ball, double q1, double p1, double angle) {
  const SaddleNormalForm& nf = ball.normal_form;
  const double rest = ball.energy - nf.lambda * q1 * p1;
  if (rest < -1e-15 * ball.energy) {
    throw std::invalid_argument(
        "normal_state: lambda q1 p1 = " + format_number(nf.lambda * q1 * p1) +
        " exceeds h = " + format_number(ball.energy));
  }
  const double r = std::sqrt(2.0 * std::max(rest, 0.0) / nf.omega_p);
  return nf.from_normal(State(q1, r * std::cos(angle), p1, r * std::sin(angle)));
}

std::vector<State> focus_asymptotic_circle(const BallCase& ball, int points) {
  if (ball.conservative()) return ball.boundary().critical_circle(points);
  const Matrix4& basis = ball.normal_form.damped.basis;
  std::vector<State> circle;
  for (int k = 0; k < points; ++k) {
    const double t = 2.0 * std::numbers::pi * k / points;
    const State d = std::cos(t) * basis.col(2) + std::sin(t) * basis.col(3);
    circle.push_back(std::sqrt(ball.energy / ball.quadratic_energy(d)) * d);
  }
  return circle;
}

Orbit sample_orbit(const BallCase& ball, std::string label, const State& dz0, double t_end,
                   int steps, const RegionFunction& inside, std::string note) {
  if (steps < 1) throw std::invalid_argument("sample_orbit: need at least one step");
  const Matrix4& A = ball.linearization.A;
  Orbit orbit;
  orbit.label = std::move(label);
  orbit.note = std::move(note);
  orbit.initial = dz0;
  orbit.outcome = ball.classify(dz0);
  const double dt = t_end / steps;
  const Matrix4 step = (A * dt).exp();
  orbit.t.push_back(0.0);
  orbit.z.push_back(dz0);
  State z = dz0;
  for (int k = 1; k <= steps; ++k) {
    const State next = step * z;
    if (inside && inside(next) < 0.0) {
      // Bisect for the exit in (t_{k-1}, t_k): inside >= 0 at lo, < 0 at hi.
      double lo = 0.0, hi = dt;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (inside((A * mid).exp() * z) >= 0.0 ? lo : hi) = mid;
      }
      orbit.t.push_back((k - 1) * dt + lo);
      orbit.z.push_back((A * lo).exp() * z);
      orbit.stopped_at_boundary = true;
      return orbit;
    }
    z = next;
    orbit.t.push_back(k * dt);
    orbit.z.push_back(z);
  }
  return orbit;
}

bool is_transit(LinearOutcome outcome) {
  return outcome == LinearOutcome::kTransitRight || outcome == LinearOutcome::kTransitLeft;
}

void require_outcome(const Orbit& orbit, LinearOutcome expected) {
  if (orbit.outcome != expected) {
    throw std::logic_error("orbit '" + orbit.label + "' (" + orbit.note + ") is " +
                           to_string(orbit.outcome) + ", expected " + to_string(expected));
  }
}

RegionFunction neck_region(const BallCase& ball, double c) {
  const Matrix4 Ci = ball.normal_form.C_inverse;
  return [Ci, c](const State& dz) {
    const State z = Ci * dz;
    return c - std::abs(z[2] - z[0]);
  };
}

RegionFunction position_box(double x_max, double y_max) {
  return [x_max, y_max](const State& dz) {
    return std::min(x_max - std::abs(dz[0]), y_max - std::abs(dz[1]));
  };
}

std::vector<State> neck_hyperbola(const BallCase& ball, double K, double c, double side, int n) {
  double a = 0.0, b = 0.0;  // |q1| range
  if (K > 0.0) {
    a = 0.5 * (-c + std::sqrt(c * c + 4 * K));
    b = 0.5 * (c + std::sqrt(c * c + 4 * K));
  } else {
    const double disc = c * c + 4 * K;
    if (disc <= 0.0) return {};
    a = 0.5 * (c - std::sqrt(disc));
    b = 0.5 * (c + std::sqrt(disc));
  }
  std::vector<State> out;
  for (int k = 0; k < n; ++k) {
    const double q = side * a * std::pow(b / a, static_cast<double>(k) / (n - 1));
    out.push_back(ball.normal_form.from_normal(State(q, 0.0, K / q, 0.0)));
  }
  return out;
}

std::vector<Orbit> neck_orbits(const BallCase& ball, double c, int steps) {
  constexpr double kPi = std::numbers::pi;
  const SaddleNormalForm& nf = ball.normal_form;
  const double s = std::sqrt(ball.energy / nf.lambda);
  McGeheeOptions options;
  options.c = c;
  const std::vector<McGeheeSphere> spheres = mcgehee_spheres(ball.boundary(), options);
  const RegionFunction R = neck_region(ball, c);
  const double t_exit = 3.0;  // cap for orbits crossing R (they need ~0.3 s)

  std::vector<Orbit> orbits;
  auto add = [&](Orbit o, LinearOutcome expected) {
    require_outcome(o, expected);
    orbits.push_back(std::move(o));
  };
  // Transit and non-transit orbits entering R on n1 (p1 = q1 + c) and n2 (p1 = q1 - c).
  add(sample_orbit(ball, "T", normal_state(ball, 0.10 * c, 1.10 * c, 0.30 * kPi), t_exit, steps, R,
                   "enters on n1, transit to the right"),
      LinearOutcome::kTransitRight);
  add(sample_orbit(ball, "T", normal_state(ball, -0.10 * c, -1.10 * c, 1.30 * kPi), t_exit, steps,
                   R, "enters on n2, transit to the left"),
      LinearOutcome::kTransitLeft);
  add(sample_orbit(ball, "NT", normal_state(ball, -0.25 * c, 0.75 * c, 1.10 * kPi), t_exit, steps,
                   R, "enters on n1, returns to n1"),
      LinearOutcome::kNonTransit);
  add(sample_orbit(ball, "NT", normal_state(ball, 0.25 * c, -0.75 * c, 0.10 * kPi), t_exit, steps,
                   R, "enters on n2, returns to n2"),
      LinearOutcome::kNonTransit);
  // Stable asymptotic orbits: from a point of a+ on n1 and on n2 (k1 = 0).
  for (const McGeheeSphere& sphere : spheres) {
    const auto& a = sphere.a_plus;
    const State dz = sphere.state_of(a[a.size() / 8], nf);
    add(sample_orbit(ball, "A", dz, 1.6, steps, {},
                     "stable asymptotic, from a+ on n" + format_number(sphere.index)),
        LinearOutcome::kAsymptotic);
  }
  // Unstable asymptotic orbits, leaving the saddle (the periodic orbit without damping).
  for (double side : {1.0, -1.0}) {
    State dz;
    std::string note;
    if (ball.conservative()) {
      dz = normal_state(ball, side * 0.01 * c, 0.0, side > 0 ? 0.6 * kPi : 1.6 * kPi);
      note = "unstable asymptotic (p1 = 0), from near the periodic orbit";
    } else {
      const State u1 = nf.damped.basis.col(0);
      dz = side * 0.01 * c / std::abs(nf.to_normal(u1)[0]) * u1;
      note = "unstable asymptotic (along the unstable eigenvector u1)";
    }
    add(sample_orbit(ball, "A", dz, t_exit, steps, R, note + (side > 0 ? ", to n2" : ", to n1")),
        LinearOutcome::kAsymptotic);
  }
  // The periodic orbit / a focus-type asymptotic orbit (q1 = p1 = 0 projection).
  {
    const State dz = focus_asymptotic_circle(ball, 8)[0];
    const double t_end = ball.conservative() ? 2 * kPi / nf.omega_p : 3.0;
    Orbit o = sample_orbit(
        ball, ball.conservative() ? "PO" : "FA", dz, t_end, steps, {},
        ball.conservative() ? "periodic orbit S1_h" : "focus-type asymptotic orbit (k1 = k2 = 0)");
    add(std::move(o), LinearOutcome::kAsymptotic);
  }
  // The fastest orbits entering R with energy h: from the corners of n1 and n2 on the
  // hyperbolas (no energy in the center plane). They bound the region swept by R's orbits.
  const double corner = 0.5 * c * (-1.0 + std::sqrt(1.0 + 4.0 * s * s / (c * c)));
  add(sample_orbit(ball, "bound", normal_state(ball, corner, corner + c, 0.0), t_exit, steps, R,
                   "upper boundary: from the corner of n1 (q1 p1 = h / lambda)"),
      LinearOutcome::kTransitRight);
  add(sample_orbit(ball, "bound", normal_state(ball, -corner, -corner - c, 0.0), t_exit, steps, R,
                   "lower boundary: from the corner of n2 (q1 p1 = h / lambda)"),
      LinearOutcome::kTransitLeft);

  return orbits;
}

std::vector<std::string> state_columns() {
  return {"x", "y", "px", "py", "pbar1", "pbar2", "q1", "q2", "p1", "p2", "energy"};
}

std::vector<double> state_values(const BallCase& ball, const State& dz) {
  const State z = ball.normal_form.to_normal(dz);
  const double I = ball.parameters.I;
  return {dz[0],
          dz[1],
          dz[2],
          dz[3],
          dz[2] / I,
          dz[3] / I,
          z[0],
          z[1],
          z[2],
          z[3],
          ball.quadratic_energy(dz)};
}

void write_orbits(StudyOutput& out, const std::string& filename, const BallCase& ball,
                  const std::vector<Orbit>& orbits) {
  std::vector<std::string> header = {"orbit", "t"};
  for (auto& c : state_columns()) header.push_back(c);
  auto csv = out.csv(filename, header);
  for (std::size_t i = 0; i < orbits.size(); ++i) {
    for (std::size_t k = 0; k < orbits[i].z.size(); ++k) {
      std::vector<double> row = {static_cast<double>(i), orbits[i].t[k]};
      for (double v : state_values(ball, orbits[i].z[k])) row.push_back(v);
      csv.row(row);
    }
  }
}

nlohmann::json orbits_json(const BallCase& ball, const std::vector<Orbit>& orbits) {
  nlohmann::json list = nlohmann::json::array();
  const LinearClassifier classifier(ball.normal_form);
  for (std::size_t i = 0; i < orbits.size(); ++i) {
    const Orbit& o = orbits[i];
    const SaddleCoefficients k = classifier.coefficients(o.initial);
    list.push_back({{"orbit", i},
                    {"label", o.label},
                    {"note", o.note},
                    {"outcome", to_string(o.outcome)},
                    {"coefficients", {{"unstable", k.unstable}, {"stable", k.stable}}},
                    {"initial_state", to_json(o.initial)},
                    {"initial_energy", ball.quadratic_energy(o.initial)},
                    {"t_end", o.t.back()},
                    {"samples", o.z.size()},
                    {"stopped_at_boundary", o.stopped_at_boundary}});
  }
  return list;
}

void write_curves(StudyOutput& out, const std::string& filename, const BallCase& ball,
                  const std::vector<std::vector<State>>& curves) {
  std::vector<std::string> header = {"curve"};
  for (auto& c : state_columns()) header.push_back(c);
  auto csv = out.csv(filename, header);
  for (std::size_t i = 0; i < curves.size(); ++i) {
    for (const State& dz : curves[i]) {
      std::vector<double> row = {static_cast<double>(i)};
      for (double v : state_values(ball, dz)) row.push_back(v);
      csv.row(row);
    }
  }
}

nlohmann::json write_named_curves(StudyOutput& out, const std::string& filename,
                                  const BallCase& ball, const std::vector<NamedCurve>& curves) {
  std::vector<std::vector<State>> states;
  nlohmann::json names = nlohmann::json::array();
  for (const auto& cv : curves) {
    states.push_back(cv.states);
    names.push_back(cv.name);
  }
  write_curves(out, filename, ball, states);
  return names;
}

namespace {

void print_usage(std::ostream& out, const std::string& study, const std::string& description,
                 const std::map<std::string, double>& defaults) {
  out << "usage: study_" << study << " [OUTPUT_DIR] [NAME=VALUE ...]\n"
      << description << "\nOUTPUT_DIR defaults to out/" << study
      << ". Parameters (NAME=VALUE, defaults):\n";
  for (const auto& [name, value] : defaults) out << "  " << name << "=" << value << '\n';
}

}  // namespace

std::optional<StudyArgs> parse_study_args(int argc, char** argv, const std::string& study,
                                          const std::string& description,
                                          const std::map<std::string, double>& defaults) {
  StudyArgs args;
  args.directory = "out/" + study;
  args.values = defaults;
  bool have_directory = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      print_usage(std::cout, study, description, defaults);
      return std::nullopt;
    }
    const auto eq = arg.find('=');
    if (eq != std::string::npos && eq > 0) {
      const std::string name = arg.substr(0, eq);
      if (!defaults.contains(name)) {
        print_usage(std::cerr, study, description, defaults);
        throw std::invalid_argument("unknown parameter '" + name + "'");
      }
      std::size_t used = 0;
      const std::string text = arg.substr(eq + 1);
      double value = 0.0;
      try {
        value = std::stod(text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != text.size() || text.empty()) {
        throw std::invalid_argument("parameter '" + name + "': '" + text + "' is not a number");
      }
      args.values[name] = value;
    } else if (!have_directory && !arg.empty() && arg[0] != '-') {
      args.directory = arg;
      have_directory = true;
    } else {
      print_usage(std::cerr, study, description, defaults);
      throw std::invalid_argument("unexpected argument '" + arg + "'");
    }
  }
  return args;
}

int run_driver(int argc, char** argv, const std::string& study, const std::string& description,
               const std::map<std::string, double>& defaults,
               const std::function<void(const StudyArgs&)>& body) {
  try {
    const auto args = parse_study_args(argc, argv, study, description, defaults);
    if (!args) return EXIT_SUCCESS;
    body(*args);
    return EXIT_SUCCESS;
  } catch (const std::exception& e) {
    std::cerr << "study_" << study << ": " << e.what() << '\n';
    return EXIT_FAILURE;
  }
}

}  // namespace escape::studies
