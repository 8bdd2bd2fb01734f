#include "escape/manifolds/stable_manifold_shooting.hpp"

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <optional>
#include <ranges>
#include <sstream>
#include <stdexcept>
#include <unsupported/Eigen/MatrixFunctions>
#include <utility>

#include "escape/core/cancellation.hpp"
#include "escape/core/flow.hpp"
#include "escape/core/format.hpp"
#include "escape/manifolds/boundary_limits.hpp"
#include "manifold_refinement.hpp"
#include "parallel_for.hpp"
#include "quadratic_graph.hpp"

namespace escape {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// kAuto refines when a flight contracts the start surface's error by less than exp(-10).
constexpr double kAutoRefineRates = 10.0;
// Newton's step limit in the unknowns (normalized units: the linear trace has radius 1).
constexpr double kMaxStep = 0.5;
constexpr int kBacktracks = 5;

// Columns: an orthonormal basis of the complement of the unit vector v.
MatrixXd complement(const VectorXd& v) {
  const Eigen::Index n = v.size();
  const Eigen::HouseholderQR<MatrixXd> qr{MatrixXd(v)};
  const MatrixXd q = qr.householderQ() * MatrixXd::Identity(n, n);
  return q.rightCols(n - 1);
}

// The unknowns of one direction: zeta, the normalized section coordinates of the start
// point's linear preimage on the section (|zeta| = 1 on the linear trace).
using Unknowns = VectorXd;

using RefineSeed = detail::RefineSeed<Unknowns>;

struct Shot {
  bool ok = false;
  std::string failure;
  VectorXd P;
  double flight_time = 0.0;
  double energy = 0.0;  // E(P) - h
  VectorXd w;           // P in the trace's normalized coordinates
  MatrixXd dw;          // dw / dzeta
  Eigen::RowVectorXd de;
  double refinement = 0.0;  // the refinement's last correction along u1, relative
};

// The residuals and Jacobian of the ray u's equations at a shot.
struct RayEquations {
  VectorXd residual;
  MatrixXd jacobian;
  double energy = 0.0;  // |E - h| / h
  double ray = 0.0;     // |T_u^T w|
};

RayEquations ray_equations(const Shot& shot, const MatrixXd& tu, double h) {
  const Eigen::Index n = shot.w.size();
  RayEquations e;
  e.residual.resize(n);
  e.jacobian.resize(n, n);
  e.residual[0] = shot.energy / h;
  e.residual.tail(n - 1) = tu.transpose() * shot.w;
  e.jacobian.row(0) = shot.de / h;
  e.jacobian.bottomRows(n - 1) = tu.transpose() * shot.dw;
  e.energy = std::abs(e.residual[0]);
  e.ray = e.residual.tail(n - 1).norm();
  return e;
}

// The Newton step of `equations`, limited to stay in the basin.
VectorXd newton_step(const RayEquations& equations) {
  VectorXd step = -equations.jacobian.fullPivLu().solve(equations.residual);
  const double length = step.norm();
  if (length > kMaxStep) step *= kMaxStep / length;
  return step;
}

// Everything fixed during one boundary computation.
class DirectionShooter {
 public:
  DirectionShooter(const TransitProblem& problem, const ManifoldShootingOptions& options)
      : system_(problem.system()),
        section_(problem.energy_section()),
        eq_(problem.saddle().state()),
        fixed_(problem.fixed()),
        energy_(problem.energy()),
        quadratic_(problem.energy_mode() == EnergyMode::kQuadratic),
        hessian_(problem.saddle().linearization.hessian),
        a_(problem.saddle().linearization.A),
        free_(problem.linear_trace().free),
        flow_(options.flow) {
    const DampedSpectrum& damped = problem.saddle().normal_form.damped;
    beta1_ = damped.beta1;
    tau_ = options.forward_time > 0.0 ? options.forward_time : 3.0 / beta1_;
    time_limit_ = options.time_limit > 0.0 ? options.time_limit : 4.0 * tau_ + 20.0 / damped.beta2;
    coarse_flow_ = flow_;
    coarse_flow_.relative_tolerance = std::max(flow_.relative_tolerance, 1e-9);
    coarse_flow_.absolute_tolerance = std::max(flow_.absolute_tolerance, 1e-11);
    refine_step_ = 3.0 / beta1_;
    refine_stages_ = std::max(1, static_cast<int>(std::ceil(options.refine_rates / 3.0)));
    unstable_ = damped.unstable;
    left_ = damped.unstable_left;

    // E^s = {n . dz = 0}: the complement of n (the left eigenvector is orthogonal to every
    // stable right eigenvector).
    basis_ = complement(left_.normalized());
    graph_ = quadratic_graph();
    // The linear section piece E^s ∩ {dz_f = d}: dz = offset + map x (the trace's affine
    // closure), x = c + E zeta, carried forward by exp(A tau).
    const SectionTrace& trace = problem.linear_trace();
    const HyperEllipsoid& e = trace.ellipsoid;
    center_ = e.center;
    normalize_ = e.semi_axes.cwiseInverse().asDiagonal() * e.axes.transpose();
    unnormalize_ = e.axes * e.semi_axes.asDiagonal();
    const MatrixXd forward = (a_ * tau_).exp();
    start_offset_ = forward * trace.displacement(center_);
    start_map_ = forward * trace.map * unnormalize_;
  }

  double forward_time() const { return tau_; }
  double time_limit() const { return time_limit_; }
  double beta1() const { return beta1_; }

  // The backward shot of the unknowns zeta: P, w(P), E(P) - h and their derivatives in zeta.
  // Refined onto W^s when `refine` (seed: the previous refined shot of the same direction,
  // updated).
  Shot shoot(const Unknowns& x, bool refine, std::optional<RefineSeed>* seed, long* shots,
             long* refinements) const {
    const Eigen::Index n = x.size();
    Shot shot;
    const VectorXd linear = start_offset_ + start_map_ * x;
    const VectorXd c = basis_.transpose() * linear;
    const VectorXd gc = graph_ * c;
    VectorXd sigma = eq_ + linear + 0.5 * c.dot(gc) * unstable_;
    MatrixXd tangents = start_map_;
    for (Eigen::Index k = 0; k < n; ++k) {
      tangents.col(k) += gc.dot(basis_.transpose() * tangents.col(k)) * unstable_;
    }
    if (refine && !refine_onto_manifold(x, sigma, tangents, seed, refinements, &shot)) return shot;

    const int i = fixed_;
    const double target = eq_[i] + section_.displacement();
    // A guard ends shots that miss the section and run away (their residuals are useless).
    const double guard = 10.0 * std::abs(section_.displacement());
    const int dof = static_cast<int>(eq_.size()) / 2;
    const VectorXd& eq = eq_;
    const std::vector<FlowEvent> events = {
        {"section", [i, target](double, const VectorXd& z) { return z[i] - target; },
         EventDirection::kAny, true},
        {"escape guard",
         [guard, eq, dof](double, const VectorXd& z) { return (z - eq).head(dof).norm() - guard; },
         EventDirection::kIncreasing, true}};
    ++*shots;
    const VariationalResult r =
        integrate_variational(system_, sigma, tangents, 0.0, -time_limit_, events, flow_);
    if (r.flow.stop != FlowStop::kTerminalEvent || r.flow.events.back().index != 0) {
      shot.failure = "the backward orbit did not reach the section: " + r.flow.message;
      return shot;
    }
    shot.P = r.flow.events.back().z;
    shot.flight_time = -r.flow.events.back().t;
    const VectorXd f = system_.vector_field(shot.P);
    const MatrixXd& v = r.tangents_at_events.back();
    // dP = V + f dT, with dT from staying on the section: (V + f dT)_i = 0.
    const MatrixXd dp = v - f * (v.row(i) / f[i]);
    const VectorXd dz = shot.P - eq_;
    VectorXd free(static_cast<Eigen::Index>(free_.size()));
    MatrixXd dfree(free.size(), n);
    for (std::size_t k = 0; k < free_.size(); ++k) {
      free[static_cast<Eigen::Index>(k)] = dz[free_[k]];
      dfree.row(static_cast<Eigen::Index>(k)) = dp.row(free_[k]);
    }
    shot.w = normalize_ * (free - center_);
    shot.dw = normalize_ * dfree;
    const VectorXd gradient =
        quadratic_ ? VectorXd(hessian_ * dz) : system_.hamiltonian_gradient(shot.P);
    shot.energy = section_.energy_of(shot.P) - energy_;
    shot.de = gradient.transpose() * dp;
    shot.ok = shot.w.allFinite() && shot.dw.allFinite() && std::isfinite(shot.energy);
    if (!shot.ok) shot.failure = "the shot's section point is not finite";
    return shot;
  }

  // The section point's free coordinates of a shot.
  VectorXd free_coordinates(const Shot& shot) const { return center_ + unnormalize_ * shot.w; }

 private:
  // G of the quadratic graph of W^s over E^s (quadratic_graph.hpp).
  MatrixXd quadratic_graph() const {
    const MatrixXd as = basis_.transpose() * a_ * basis_;
    return detail::quadratic_graph<Eigen::Dynamic>(system_, eq_, basis_, left_, as, beta1_);
  }

  // Refinement of a start point onto W^s (manifold_refinement.hpp); the seed is updated. A
  // shot whose seed's prediction replaced the flight reports the seed's last correction.
  bool refine_onto_manifold(const Unknowns& x, VectorXd& sigma, MatrixXd& tangents,
                            std::optional<RefineSeed>* seed, long* integrations, Shot* shot) const {
    const detail::RefinementChart<DynamicalSystem, VectorXd, MatrixXd, MatrixXd> chart{
        system_, eq_,   unstable_,    left_,        basis_,
        graph_,  flow_, coarse_flow_, refine_step_, refine_stages_};
    const detail::Refinement<Unknowns> r = detail::refine_onto_manifold(
        chart, sigma, tangents, x, seed->has_value() ? &**seed : nullptr, integrations);
    if (!r.ok) {
      shot->failure = r.failure;
      return false;
    }
    shot->refinement = r.seed.correction;
    *seed = r.seed;
    return true;
  }

  const DynamicalSystem& system_;
  const EnergySection& section_;
  VectorXd eq_;
  int fixed_;
  double energy_;
  bool quadratic_;
  MatrixXd hessian_;
  MatrixXd a_;  // A = M + D at the saddle
  std::vector<int> free_;
  FlowOptions flow_, coarse_flow_;
  double beta1_ = 0.0, tau_ = 0.0, time_limit_ = 0.0, refine_step_ = 0.0;
  int refine_stages_ = 1;
  VectorXd unstable_, left_;
  MatrixXd basis_;  // B, orthonormal, of E^s
  MatrixXd graph_;  // G
  // zeta -> exp(A tau) dz(c + E zeta): the linear start point, offset + map zeta.
  VectorXd start_offset_;
  MatrixXd start_map_;
  VectorXd center_;
  MatrixXd normalize_, unnormalize_;
};

// One direction's solution: its unknowns, the converged shot (for its neighbours'
// predictors), the refinement seed and what it cost.
struct RaySolution {
  bool ok = false;
  std::string failure;
  Unknowns x;
  Shot shot;
  std::optional<RefineSeed> seed;
  ManifoldShot details;
  long refinements = 0;  // forward flights (details.shots counts the backward ones)
};

// Adds what `other` cost (flights, Newton iterations, midpoints) to `to`.
void add_cost(RaySolution& to, const RaySolution& other) {
  to.details.shots += other.details.shots;
  to.details.newton_iterations += other.details.newton_iterations;
  to.details.halvings += other.details.halvings;
  to.refinements += other.refinements;
}

class DirectionSolver {
 public:
  DirectionSolver(const DirectionShooter& shooter, const ManifoldShootingOptions& options, double h)
      : shooter_(shooter),
        options_(options),
        h_(h),
        refine_(options.refine_start == StartRefinement::kOn ||
                (options.refine_start == StartRefinement::kAuto &&
                 shooter.beta1() * shooter.forward_time() < kAutoRefineRates)) {}

  bool refines() const { return refine_; }

  bool converged(const RayEquations& e) const {
    return e.energy <= options_.tolerance && e.ray <= options_.tolerance;
  }

  // Newton on the equations of direction u from x0.
  RaySolution solve(const VectorXd& u, const Unknowns& x0, std::optional<RefineSeed> seed) const {
    RaySolution out;
    out.details.refined = refine_;
    const MatrixXd tu = complement(u);
    long shots = 0;
    auto shoot = [&](const Unknowns& x, std::optional<RefineSeed>* s) {
      return shooter_.shoot(x, refine_, s, &shots, &out.refinements);
    };
    auto finish = [&](bool ok, std::string failure) {
      out.ok = ok;
      out.failure = std::move(failure);
      out.details.shots += static_cast<int>(shots);
      return out;
    };
    Unknowns x = x0;
    Shot shot = shoot(x, &seed);
    if (!shot.ok) return finish(false, shot.failure);
    RayEquations e = ray_equations(shot, tu, h_);
    for (int iteration = 0;; ++iteration) {
      if (converged(e)) {
        if (!(u.dot(shot.w) > 0.0)) return finish(false, "converged onto the opposite ray");
        out.x = x;
        out.details.start = x;
        out.details.flight_time = shot.flight_time;
        out.details.newton_iterations += iteration;
        out.details.energy_residual = e.residual[0];
        out.details.ray_residual = e.ray;
        out.details.refinement = shot.refinement;
        out.shot = std::move(shot);
        out.seed = std::move(seed);
        return finish(true, "");
      }
      if (iteration >= options_.max_newton_iterations) {
        out.details.newton_iterations += iteration;
        return finish(false, "Newton did not converge in " + format_number(iteration) +
                                 " iterations: energy residual " + format_number(e.energy) +
                                 ", ray residual " + format_number(e.ray));
      }
      VectorXd step = newton_step(e);
      if (!step.allFinite()) return finish(false, "singular Jacobian of the ray's equations");
      // Halve the step while the residual grows (or the shot fails).
      bool accepted = false;
      std::string why;
      for (int halving = 0; halving <= kBacktracks && !accepted; ++halving, step *= 0.5) {
        const Unknowns trial = x + step;
        std::optional<RefineSeed> trial_seed = seed;
        Shot next = shoot(trial, &trial_seed);
        if (!next.ok) {
          why = next.failure;
          continue;
        }
        const RayEquations next_e = ray_equations(next, tu, h_);
        if (next_e.residual.norm() < e.residual.norm() || converged(next_e)) {
          x = trial;
          shot = std::move(next);
          e = next_e;
          seed = std::move(trial_seed);
          accepted = true;
        } else {
          why = "the residual grew to " + format_number(next_e.residual.norm()) + " from " +
                format_number(e.residual.norm());
        }
      }
      if (!accepted) {
        out.details.newton_iterations += iteration + 1;
        return finish(false, "Newton stalled: " + why);
      }
    }
  }

  // The Newton step of direction u's equations from a solved neighbour's last shot.
  Unknowns predict(const RaySolution& from, const VectorXd& u) const {
    const RayEquations e = ray_equations(from.shot, complement(u), h_);
    const VectorXd step = newton_step(e);
    if (!step.allFinite()) return from.x;
    return from.x + step;
  }

  // Direction u from the solved neighbour `from` (of direction from_u), through midpoints
  // where Newton fails.
  RaySolution continue_to(const RaySolution& from, const VectorXd& from_u, const VectorXd& u,
                          int depth = 0) const {
    RaySolution direct = solve(u, predict(from, u), from.seed);
    if (direct.ok) return direct;
    if (depth >= options_.max_halvings) return direct;
    const VectorXd sum = from_u + u;
    if (!(sum.norm() > 1e-8)) return direct;
    const VectorXd mid = sum.normalized();
    RaySolution half = continue_to(from, from_u, mid, depth + 1);
    if (!half.ok) {
      add_cost(direct, half);
      return direct;
    }
    RaySolution out = continue_to(half, mid, u, depth + 1);
    add_cost(out, direct);
    add_cost(out, half);
    ++out.details.halvings;
    return out;
  }

 private:
  const DirectionShooter& shooter_;
  const ManifoldShootingOptions& options_;
  double h_;
  bool refine_;
};

// The index among `candidates` that `usable` accepts whose direction is nearest u (the
// largest dot product, the first of equals); -1 when none is.
template <class Candidates, class Usable>
int nearest_direction(const std::vector<VectorXd>& directions, const VectorXd& u,
                      const Candidates& candidates, Usable usable) {
  int best = -1;
  double closest = -2.0;
  for (const int k : candidates) {
    if (!usable(k)) continue;
    const double c = u.dot(directions[static_cast<std::size_t>(k)]);
    if (c > closest) {
      closest = c;
      best = k;
    }
  }
  return best;
}

// A nearest-neighbour tour of the directions from `first`.
std::vector<int> nearest_neighbour_tour(const std::vector<VectorXd>& directions, int first) {
  const int n = static_cast<int>(directions.size());
  std::vector<int> tour{first};
  std::vector<char> visited(static_cast<std::size_t>(n), 0);
  visited[static_cast<std::size_t>(first)] = 1;
  for (int step = 1; step < n; ++step) {
    const int next = nearest_direction(
        directions, directions[static_cast<std::size_t>(tour.back())], std::views::iota(0, n),
        [&](int k) { return !visited[static_cast<std::size_t>(k)]; });
    visited[static_cast<std::size_t>(next)] = 1;
    tour.push_back(next);
  }
  return tour;
}

// The solved candidate nearest to u; -1 when none is solved.
int nearest_solved(const std::vector<VectorXd>& directions, const std::vector<RaySolution>& solved,
                   const std::vector<int>& candidates, const VectorXd& u) {
  return nearest_direction(directions, u, candidates,
                           [&](int k) { return solved[static_cast<std::size_t>(k)].ok; });
}

void check_problem(const TransitProblem& problem, const ManifoldShootingOptions& options) {
  const char* who = "stable_manifold_boundary (N DOF): ";
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument(who + error);
  const DampedSpectrum& damped = problem.saddle().normal_form.damped;
  if (!damped.saddle) {
    throw std::invalid_argument(std::string(who) + "the equilibrium is not an index-1 saddle (" +
                                damped.description + ")");
  }
  if (!damped.damped || problem.system().is_conservative()) {
    throw std::invalid_argument(
        std::string(who) +
        "needs a damped saddle; without damping the stable set of energy h is the stable "
        "manifold of the centre manifold's orbits (the tube), not of the saddle (use the "
        "bisection)");
  }
  if (!problem.reaches_section()) {
    throw std::invalid_argument(std::string(who) + "needs the linear trace to start from, but " +
                                problem.linear_trace().reason);
  }
}

}  // namespace

bool ManifoldShootingOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (const std::string e = boundary_points_error(rays, 1, "rays"); !e.empty()) return fail(e);
  if (const std::string e = boundary_tolerance_error(tolerance, "tolerance"); !e.empty()) {
    return fail(e);
  }
  if (!(forward_time >= 0.0) || !std::isfinite(forward_time)) {
    return fail("forward_time must be >= 0 (0: 14 / beta1), got " + format_number(forward_time));
  }
  if (!(time_limit >= 0.0) || !std::isfinite(time_limit)) {
    return fail("time_limit must be >= 0 (0: automatic), got " + format_number(time_limit));
  }
  if (max_newton_iterations < 1) {
    return fail("max_newton_iterations must be >= 1, got " + format_number(max_newton_iterations));
  }
  if (max_halvings < 0 || max_halvings > 20) {
    return fail("max_halvings must be 0..20, got " + format_number(max_halvings));
  }
  if (chunks < 1) return fail("chunks must be >= 1, got " + format_number(chunks));
  if (!(refine_rates > 0.0) || !std::isfinite(refine_rates)) {
    return fail("refine_rates must be > 0 (forward time in units of 1 / beta1), got " +
                format_number(refine_rates));
  }
  if (threads < 0) {
    return fail("threads must be >= 0 (0: all hardware threads), got " + format_number(threads));
  }
  if (flow.method == FlowMethod::kBdf) {
    return fail("flow.method = bdf: the variational equations need another method");
  }
  return flow.IsValid(error);
}

std::string ManifoldShootingSummary::BriefReport() const {
  std::ostringstream out;
  out << "stable manifold (N DOF): " << rays_ok << "/" << rays << " directions, " << shots
      << " variational shots (" << newton_iterations << " Newton iterations, " << halvings
      << " midpoints), tolerance " << tolerance << ", tau " << forward_time << ", flights from "
      << min_flight_time << "; start at rho " << start_scale << " after " << start_shots
      << " shots; " << refined_rays << " directions refined onto W^s (" << refinement_integrations
      << " forward flights, last correction <= " << max_refinement << "); " << chunks
      << " pieces on " << threads << " thread(s), " << wall_seconds << " s wall, " << cpu_seconds
      << " s CPU";
  return out.str();
}

TransitBoundary stable_manifold_boundary(const TransitProblem& problem,
                                         const ManifoldShootingOptions& options) {
  check_problem(problem, options);
  const auto start_time = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  const double h = problem.energy();
  const DirectionShooter shooter(problem, options);
  const DirectionSolver solver(shooter, options, h);
  const HyperEllipsoid& reference = problem.linear_trace().ellipsoid;
  const std::vector<VectorXd> directions = sphere_directions(reference.dimension(), options.rays);

  auto details = std::make_shared<ManifoldShootingDetails>();
  ManifoldShootingSummary& summary = details->summary;
  summary.rays = options.rays;
  summary.tolerance = options.tolerance;
  summary.forward_time = shooter.forward_time();

  // The start: the scalar Newton iteration on the energy along the first direction's ray
  // of unknowns, zeta = rho u (rho = 1: the linear trace point). Its section point lies on
  // some direction (where the nonlinear flight lands), for which it is then an exact solution.
  const VectorXd& u_first = directions.front();
  double rho = 1.0;
  Unknowns x = u_first;
  std::optional<RefineSeed> start_seed;  // the refinement's, between the start's shots
  long start_shots = 0, start_refinements = 0;
  const bool refine_first = solver.refines();
  Shot shot;
  bool started = false;
  std::string start_failure = "no shot";
  for (int iteration = 0; iteration < 2 * options.max_newton_iterations; ++iteration) {
    x = rho * u_first;
    shot = shooter.shoot(x, refine_first, &start_seed, &start_shots, &start_refinements);
    if (!shot.ok) {
      start_failure = shot.failure;
      break;
    }
    if (std::abs(shot.energy) <= options.tolerance * h && shot.w.norm() > 0.0) {
      started = true;
      break;
    }
    const double slope = shot.de.dot(u_first);  // dE / drho
    double step = slope > 0.0 ? -shot.energy / slope : -0.3 * rho;
    if (!(slope > 0.0) && shot.energy < 0.0) step = -step;
    if (!std::isfinite(step)) break;
    rho += std::clamp(step, -0.5 * rho, 0.5 * rho);  // rho stays positive
    start_failure = "the energy residual is still " + format_number(shot.energy / h);
  }
  summary.start_shots = static_cast<int>(start_shots);
  if (!started) {
    throw std::runtime_error(
        "stable_manifold_boundary (N DOF): no start point on W^s: the scalar Newton iteration "
        "on the energy from the first direction's linear trace point failed (" +
        start_failure + ")");
  }
  summary.start_scale = rho;
  summary.start_flight_time = shot.flight_time;
  RaySolution start;
  start.ok = true;
  start.x = x;
  start.details.refined = refine_first;
  start.details.start = x;
  start.details.flight_time = shot.flight_time;
  start.shot = shot;
  const VectorXd start_u = shot.w.normalized();

  const int first = nearest_direction(directions, start_u, std::views::iota(0, options.rays),
                                      [](int) { return true; });
  const std::vector<int> tour = nearest_neighbour_tour(directions, first);
  const int chunks = std::min(options.chunks, options.rays);
  summary.chunks = chunks;
  auto chunk_begin = [&](int c) {
    return static_cast<int>(static_cast<long>(c) * options.rays / chunks);
  };
  std::vector<RaySolution> solutions(directions.size());
  std::vector<int> heads;
  std::atomic<int> done{0};
  auto report = [&] {
    if (options.progress) options.progress(++done, options.rays);
  };
  auto solve_from = [&](int k, int neighbour, const RaySolution& from, const VectorXd& from_u) {
    throw_if_cancelled();
    const VectorXd& u = directions[static_cast<std::size_t>(k)];
    RaySolution s;
    try {
      s = solver.continue_to(from, from_u, u);
    } catch (const std::exception& e) {  // e.g. a collision: a failed direction
      s.ok = false;
      s.failure = std::string("exception: ") + e.what();
    }
    s.details.neighbour = neighbour;
    solutions[static_cast<std::size_t>(k)] = std::move(s);
    report();
  };
  // The pieces' first directions, one after the other, each from the nearest one solved.
  for (int c = 0; c < chunks; ++c) {
    const int k = tour[static_cast<std::size_t>(chunk_begin(c))];
    const int from =
        nearest_solved(directions, solutions, heads, directions[static_cast<std::size_t>(k)]);
    if (from < 0) {
      solve_from(k, -1, start, start_u);
    } else {
      solve_from(k, from, solutions[static_cast<std::size_t>(from)],
                 directions[static_cast<std::size_t>(from)]);
    }
    heads.push_back(k);
  }
  // The pieces in parallel: each direction from the nearest solved one of its piece or a head.
  summary.threads = detail::parallel_for(chunks, options.threads, [&](int c) {
    std::vector<int> candidates = heads;
    for (int q = chunk_begin(c) + 1; q < chunk_begin(c + 1); ++q) {
      const int k = tour[static_cast<std::size_t>(q)];
      const VectorXd& u = directions[static_cast<std::size_t>(k)];
      const int from = nearest_solved(directions, solutions, candidates, u);
      if (from < 0) {
        RaySolution failed;
        failed.failure = "no solved direction to continue from";
        solutions[static_cast<std::size_t>(k)] = std::move(failed);
        report();
        continue;
      }
      solve_from(k, from, solutions[static_cast<std::size_t>(from)],
                 directions[static_cast<std::size_t>(from)]);
      candidates.push_back(k);
    }
  });

  TransitBoundary result;
  result.method = BoundaryMethod::kManifold;
  result.reference = reference;
  result.frame = DirectionFrame::kPrincipal;
  details->time_limit = shooter.time_limit();
  summary.refinement_integrations = start_refinements;
  bool any_flight = false;
  for (std::size_t k = 0; k < directions.size(); ++k) {
    const RaySolution& s = solutions[k];
    BoundaryPoint p;
    p.ok = s.ok;
    p.failure = s.failure;
    p.direction = directions[k];
    p.integrations = s.details.shots + s.refinements;
    summary.shots += s.details.shots;
    summary.refinement_integrations += s.refinements;
    summary.newton_iterations += s.details.newton_iterations;
    summary.halvings += s.details.halvings;
    if (s.ok) {
      p.point = shooter.free_coordinates(s.shot);
      p.state = s.shot.P;
      p.radius = directions[k].dot(s.shot.w);
      ++summary.rays_ok;
      if (s.details.refined) ++summary.refined_rays;
      summary.max_refinement = std::max(summary.max_refinement, s.details.refinement);
      summary.min_flight_time = any_flight
                                    ? std::min(summary.min_flight_time, s.details.flight_time)
                                    : s.details.flight_time;
      any_flight = true;
    }
    result.points.push_back(std::move(p));
    details->rays.push_back(s.details);
  }
  summary.shots += summary.start_shots;
  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  summary.cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  BoundarySummary& common = result.summary;
  common.rays = options.rays;
  common.rays_ok = summary.rays_ok;
  common.rays_failed = options.rays - summary.rays_ok;
  common.integrations = summary.shots + summary.refinement_integrations;
  common.newton_iterations = summary.newton_iterations;
  common.threads = summary.threads;
  common.tolerance = options.tolerance;
  common.wall_seconds = summary.wall_seconds;
  common.cpu_seconds = summary.cpu_seconds;
  result.stop = summary.rays_ok == options.rays ? BoundaryStop::kComplete : BoundaryStop::kPartial;
  result.message = summary.BriefReport();
  result.manifold_shooting = std::move(details);
  return result;
}

}  // namespace escape
