#pragma once
// Shared pieces of the figure drivers for the ball on a stationary or rotating saddle surface
// (Zhong & Ross, sections 2, 3.1 and 4.1): the ball's linear objects built from its
// parameters, exact linear orbits (matrix exponential), and their CSV / JSON output.
//
//   BallCase ball = make_ball_case("dissipative", /*omega=*/0.0, /*c_d=*/2.0, /*h=*/0.01);
//   Orbit t = sample_orbit(ball, "T", dz0, /*t_end=*/2.0, /*steps=*/400, leaves_neck(ball, c));
//   write_orbits(out, "dissipative_orbits.csv", ball, {t, ...});
//   meta["cases"]["dissipative"] = describe(ball);
//
// Conventions (docs/theory.md): states are displacements dz = (x, y, p_x, p_y) from the
// saddle in the model's canonical coordinates; energies are the model's own H2 (the paper's
// re-scaled energy is H2 / I); the paper's re-scaled momenta are pbar = p / I and its
// positions are qbar = (x, y). Normal-form coordinates z = (q1, q2, p1, p2) = C^-1 dz.

#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "escape/core/configuration_region.hpp"
#include "escape/core/linear_classifier.hpp"
#include "escape/core/linearization.hpp"
#include "escape/core/models/ball_on_surface.hpp"
#include "escape/core/normal_form.hpp"
#include "escape/core/transition_boundary.hpp"
#include "escape/core/types.hpp"
#include "study_output.hpp"

namespace escape::studies {

// The ball's linearization at the saddle (the origin), its normal form and the energy h of
// the pictures.
struct BallCase {
  std::string name;  // e.g. "conservative", "dissipative"
  BallParameters parameters;
  TwoDofLinearization linearization;
  SaddleNormalForm normal_form;
  double energy = 0.0;  // h, in the model's H2

  bool conservative() const { return parameters.c_d == 0.0; }
  // The tube (conservative) or ellipsoid (dissipative) of energy h.
  LinearTransitionBoundary boundary(TubeBranch branch = TubeBranch::kStable) const;
  LinearOutcome classify(const State& dz) const;
  double quadratic_energy(const State& dz) const { return linearization.quadratic_energy(dz); }
};

// Default ball (k1, k2, g of BallParameters) with the given rotation, damping coefficient
// (internal damping), inertia factor and energy. Throws if the saddle is not saddle x center.
BallCase make_ball_case(std::string name, double omega, double c_d, double energy,
                        double inertia = 7.0 / 5.0);

// Everything about a case worth recording: parameters, h (ours and the paper's), lambda,
// omega_p, the damped spectrum, coupling, C and Delta.
nlohmann::json describe(const BallCase& ball);
nlohmann::json to_json(const BallParameters& parameters);
nlohmann::json to_json(const State& z);
nlohmann::json to_json(const Matrix4& m);

// The displacement with normal-form saddle coordinates (q1, p1) and energy h, the rest of
// the energy in the center plane at phase `angle`: (q2, p2) = r (cos, sin) angle. Throws
// std::invalid_argument if lambda q1 p1 > h.
State normal_state(const BallCase& ball, double q1, double p1, double angle);

// The focus-type asymptotic initial conditions of energy h: {k1 = k2 = 0, H2 = h}, the
// plane of the focus eigenvectors (u3, u4) of A cut by the energy. Without damping this is
// the periodic orbit (the critical circle S^1_h). For the uncoupled stationary ball it
// equals the critical circle {q1 = p1 = 0, H2 = h}; for the coupled rotating ball it does
// not.
std::vector<State> focus_asymptotic_circle(const BallCase& ball, int points = 256);

// A sampled linear orbit: dz(t) = exp(A t) dz0, t in [0, t_end] (t_end < 0 runs backwards).
struct Orbit {
  std::string label;  // what the figure calls it: "T", "NT", "A", "SA", "FA", ...
  std::string note;   // free text, e.g. "on n1, entering"
  State initial = State::Zero();
  LinearOutcome outcome = LinearOutcome::kAsymptotic;  // of the initial condition
  std::vector<double> t;
  std::vector<State> z;
  bool stopped_at_boundary = false;  // left the region given to sample_orbit
};

// inside(dz) > 0 inside a region; sample_orbit stops where it becomes negative again (the
// exit point is located by bisection), so an orbit may start on the region's boundary.
using RegionFunction = std::function<double(const State&)>;

Orbit sample_orbit(const BallCase& ball, std::string label, const State& dz0, double t_end,
                   int steps, const RegionFunction& inside = {}, std::string note = "");

bool is_transit(LinearOutcome outcome);
// Throws std::logic_error naming the orbit unless the classifier gives `expected` for its
// initial condition (so that a figure never labels an orbit wrongly).
void require_outcome(const Orbit& orbit, LinearOutcome expected);

// The neck region |p1 - q1| <= c of the normal form, and a box |x| <= x_max, |y| <= y_max
// in positions.
RegionFunction neck_region(const BallCase& ball, double c);
RegionFunction position_box(double x_max, double y_max);

// The example orbits of the neck region R = {H2 = h, |p1 - q1| <= c} (figures "conservative
// eigen flow", "B: dissipative eigen flow", "R: dissipative eigenspace"), each checked with
// the classifier: two transit (T) and two non-transit (NT) orbits entering on n1 / n2,
// stable asymptotic orbits from a+ on n1 and n2 and unstable ones leaving the saddle (A),
// the periodic orbit (PO) or a focus-type asymptotic orbit (FA), and the two fastest orbits
// entering R from the corners of n1, n2 on q1 p1 = h / lambda ("bound"; notes "upper
// boundary", "lower boundary").
std::vector<Orbit> neck_orbits(const BallCase& ball, double c, int steps = 1500);

// A named curve of states (e.g. "hyperbola_upper"); written by write_named_curves.
struct NamedCurve {
  std::string name;
  std::vector<State> states;
};

// The branch of q1 p1 = K inside |p1 - q1| <= c (normal form, q2 = p2 = 0): K > 0 in the
// quadrant sign(q1) = side, K < 0 in the lobe of n1 (side < 0) or n2 (side > 0).
std::vector<State> neck_hyperbola(const BallCase& ball, double K, double c, double side,
                                  int points = 200);

// CSV columns of a state: x, y, px, py (displacements, canonical), pbar1, pbar2 (the
// paper's p / I), q1, q2, p1, p2 (normal form), energy (H2).
std::vector<std::string> state_columns();
std::vector<double> state_values(const BallCase& ball, const State& dz);

// orbits CSV: columns orbit (index into the list), t, then state_columns().
void write_orbits(StudyOutput& out, const std::string& filename, const BallCase& ball,
                  const std::vector<Orbit>& orbits);
// The orbits' labels, notes, initial states and outcomes, for meta.json.
nlohmann::json orbits_json(const BallCase& ball, const std::vector<Orbit>& orbits);

// curves CSV: columns curve (index), then state_columns(); each curve a list of states.
void write_curves(StudyOutput& out, const std::string& filename, const BallCase& ball,
                  const std::vector<std::vector<State>>& curves);

// Writes the curves (write_curves) and returns their names in order, for meta.json.
nlohmann::json write_named_curves(StudyOutput& out, const std::string& filename,
                                  const BallCase& ball, const std::vector<NamedCurve>& curves);

// Command line of every figure driver: [OUTPUT_DIR] [NAME=VALUE ...] with NAME one of the
// driver's numeric parameters (defaults given). Returns nullopt after printing --help.
struct StudyArgs {
  std::filesystem::path directory;
  std::map<std::string, double> values;
  double operator[](const std::string& name) const { return values.at(name); }
};

// A study's conservative (c_d = 0) and dissipative (c_d = args["c_d"]) ball at energy
// args["h"] and inertia factor args["I"], on the surface rotating at args["omega"] (0 for a
// study without an "omega" argument: the stationary surface).
struct BallCasePair {
  BallCase conservative;
  BallCase dissipative;
};
BallCasePair make_ball_cases(const StudyArgs& args);

std::optional<StudyArgs> parse_study_args(int argc, char** argv, const std::string& study,
                                          const std::string& description,
                                          const std::map<std::string, double>& defaults);

// main() of a driver: parses the arguments and runs `body`, reporting exceptions.
int run_driver(int argc, char** argv, const std::string& study, const std::string& description,
               const std::map<std::string, double>& defaults,
               const std::function<void(const StudyArgs&)>& body);

}  // namespace escape::studies
