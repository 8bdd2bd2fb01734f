#include "escape/manifolds/configuration_transit_region.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <boost/math/tools/minima.hpp>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "escape/core/format.hpp"
#include "escape/core/transition_boundary.hpp"
#include "fixed_size_forms.hpp"
#include "parallel_for.hpp"

namespace escape {
namespace {

const char* const kPositionPlane = "the region is computed in the position plane";

Eigen::Vector2d unit(double angle) {
  return Eigen::Vector2d(std::cos(angle), std::sin(angle));
}

// An undecided orbit: it ends the ray (reported, never guessed).
struct Undecided {
  std::string message;
};

struct RayContext {
  const NeckClassifier& neck;
  const PositionEnergy& energy;
  State equilibrium;
  State unstable;  // k1 = unstable . (z - z*): > 0 escapes to the right in the linear system
  Eigen::Vector2d center;
  Eigen::Matrix2d map;  // reference units -> displacements
  const TransitRegionOptions& options;
  double angle_tolerance;
};

// The tip of the minority tongue found so far.
struct Tip {
  double radius = -1.0;
  double psi = 0.0;
  State state = State::Zero();
};

class RayRun {
 public:
  RayRun(const RayContext& ctx, TransitRegionRay* ray)
      : ctx_(ctx), ray_(ray), dir_(ctx.map * unit(ray->angle)) {}

  void run() {
    double psi = 0.0;
    int side = 0;
    predict(&psi, &side);
    for (int attempt = 0; attempt < 2; ++attempt) {
      const Tip tip = maximize(psi, side);
      if (tip.radius > 0.0 && exit_side(tip.radius, tip.psi + std::numbers::pi) == -side) {
        ray_->ok = true;
        ray_->failure.clear();
        ray_->radius = tip.radius;
        ray_->momentum_angle = std::remainder(tip.psi, 2.0 * std::numbers::pi);
        ray_->minority_exit = side;
        ray_->point = position(tip.radius);
        ray_->state = tip.state;
        return;
      }
      // The other exit is the rare one here (a ray near where the two parts of the
      // boundary meet): redo the ray with it.
      ray_->failure = tip.radius > 0.0 ? "the majority exit is missing at the tip r = " +
                                             format_number(tip.radius) + " for either minority side"
                                       : "no minority exit along the ray for either side";
      side = -side;
      psi += std::numbers::pi;
      ++redone_;
    }
  }

  int redone() const { return redone_; }

 private:
  Eigen::Vector2d position(double r) const { return ctx_.center + r * dir_; }

  // Exit side (+1 right, -1 left) of the state at (r, psi); 0 where there is no such state
  // (beyond the zero-velocity curve) or it lies outside the neck. Throws Undecided.
  int exit_side(double r, double psi, State* state = nullptr) {
    const Eigen::Vector2d dx = position(r);
    const std::optional<MomentumEllipse> m = ctx_.energy.momenta(dx);
    if (!m) return 0;
    const State z = ctx_.energy.state(dx, m->momentum(psi));
    if (std::abs(ctx_.neck.neck_coordinate(z)) >= ctx_.neck.half_width()) return 0;
    if (state != nullptr) *state = z;
    ++ray_->integrations;
    const NeckResult result = ctx_.neck.classify(z);
    if (result.outcome == NeckOutcome::kUndecided) {
      ++ray_->undecided;
      std::ostringstream why;
      why << "undecided orbit at r = " << r << ", psi = " << psi << ": " << result.message;
      throw Undecided{why.str()};
    }
    return result.exit_side;
  }

  // The end r_m(psi) of the minority exit `side` along psi, by bisection from a bracket
  // found around `guess`; 0 when no minority exit is found at or below it.
  double minority_end(double psi, int side, double guess, State* tip) {
    ++ray_->brent_evaluations;
    const TransitRegionOptions& o = ctx_.options;
    double lo = 0.0;
    double hi = 0.0;
    State s = State::Zero();
    State lo_state = State::Zero();
    double step = o.step * std::max(guess, 0.1);
    int steps = 0;
    if (exit_side(guess, psi, &s) == side) {
      lo = guess;
      lo_state = s;
      hi = lo + step;
      while (exit_side(hi, psi, &s) == side) {
        lo = hi;
        lo_state = s;
        step *= 2.0;
        hi = lo + step;
        if (++steps > o.max_steps) {
          throw std::runtime_error("the minority exit does not end along the ray (r > " +
                                   format_number(lo) + ")");
        }
      }
    } else {
      hi = guess;
      lo = std::max(0.0, hi - step);
      while (exit_side(lo, psi, &s) != side) {
        if (lo == 0.0 || ++steps > o.max_steps) return 0.0;
        hi = lo;
        step *= 2.0;
        lo = std::max(0.0, hi - step);
      }
      lo_state = s;
    }
    while (hi - lo > o.tolerance) {
      const double mid = 0.5 * (lo + hi);
      if (exit_side(mid, psi, &s) == side) {
        lo = mid;
        lo_state = s;
      } else {
        hi = mid;
      }
    }
    *tip = lo_state;
    return lo;
  }

  // The linear prediction at r = 1: k1 on the momentum ellipse is k0 + b . (cos, sin) psi;
  // the rare sign is the one k0 does not have, taken only around the extremum.
  void predict(double* psi, int* side) const {
    const Eigen::Vector2d dx = position(1.0);
    const std::optional<MomentumEllipse> m = ctx_.energy.momenta(dx);
    if (!m) {
      throw std::runtime_error("the reference ellipse reaches beyond the zero-velocity curve");
    }
    const State z = ctx_.energy.state(dx, m->center);
    const double k0 = ctx_.unstable.dot(z - ctx_.equilibrium);
    const Eigen::Vector2d b = m->axes.transpose() * ctx_.unstable.tail<2>();
    *side = k0 < 0.0 ? 1 : -1;
    *psi = *side > 0 ? std::atan2(b[1], b[0]) : std::atan2(-b[1], -b[0]);
  }

  // max over psi of r_m(psi) by Brent's method (Boost) on a bracket around psi0.
  Tip maximize(double psi0, int side) {
    const TransitRegionOptions& o = ctx_.options;
    Tip best;
    double guess = 1.0;
    auto f = [&](double psi) {
      State s = State::Zero();
      const double r = minority_end(psi, side, guess, &s);
      if (r > best.radius) {
        best = Tip{r, psi, s};
        guess = r;
      }
      return -r;
    };
    double center = psi0;
    const double half = o.search_half_width;
    // Brent works to a relative precision in its variable: search x in [1, 3].
    const int bits = 1 + static_cast<int>(std::ceil(std::log2(3.0 * half / ctx_.angle_tolerance)));
    for (int widen = 0; widen <= o.max_widenings; ++widen) {
      auto g = [&](double x) { return f(center + half * (x - 2.0)); };
      std::uintmax_t iterations = static_cast<std::uintmax_t>(o.max_brent_iterations);
      boost::math::tools::brent_find_minima(g, 1.0, 3.0, bits, iterations);
      if (best.radius <= 0.0) return best;
      // Inside the bracket: done; on its edge: move the bracket there and search again.
      if (std::abs(best.psi - center) < half - 2.0 * ctx_.angle_tolerance) break;
      center = best.psi;
    }
    return best;
  }

  const RayContext& ctx_;
  TransitRegionRay* ray_;
  Eigen::Vector2d dir_;
  int redone_ = 0;
};

}  // namespace

Eigen::Vector2d MomentumEllipse::momentum(double psi) const {
  return center + axes * unit(psi);
}

PositionEnergy::PositionEnergy(const DynamicalSystem& system, const Saddle& saddle, double energy,
                               EnergyMode mode)
    : system_(system),
      saddle_(detail::fixed_size_saddle(saddle, "PositionEnergy", kPositionPlane)),
      energy_(energy),
      mode_(mode),
      saddle_energy_(system.hamiltonian(saddle.state())) {
  if (!(energy > 0.0) || !std::isfinite(energy)) {
    throw std::invalid_argument("PositionEnergy: the energy above the saddle must be > 0, got " +
                                format_number(energy));
  }
}

double PositionEnergy::energy_of(const State& z) const {
  if (mode_ == EnergyMode::kQuadratic) {
    return saddle_.linearization.quadratic_energy(z - saddle_.state());
  }
  return system_.hamiltonian(Eigen::VectorXd(z)) - saddle_energy_;
}

State PositionEnergy::state(const Eigen::Vector2d& dx, const Eigen::Vector2d& p) const {
  State z = saddle_.state();
  z.head<2>() += dx;
  z.tail<2>() = p;
  return z;
}

std::optional<MomentumEllipse> PositionEnergy::momenta(const Eigen::Vector2d& dx) const {
  // E is quadratic in p (checked): fit it from unit steps around the saddle's momentum.
  const Eigen::Vector2d p0 = saddle_.state().tail<2>();
  auto e = [&](double a, double b) { return energy_of(state(dx, p0 + Eigen::Vector2d(a, b))); };
  const double e0 = e(0, 0), xp = e(1, 0), xm = e(-1, 0), yp = e(0, 1), ym = e(0, -1);
  const double xy = e(1, 1);
  const Eigen::Vector2d g(0.5 * (xp - xm), 0.5 * (yp - ym));
  Eigen::Matrix2d P;
  P(0, 0) = xp - 2.0 * e0 + xm;
  P(1, 1) = yp - 2.0 * e0 + ym;
  P(0, 1) = P(1, 0) = xy - xp - yp + e0;
  const Eigen::Vector2d d(0.37, -0.61);
  const double scale = 1.0 + std::max({std::abs(e0), std::abs(xp), std::abs(xm), std::abs(yp),
                                       std::abs(ym), std::abs(xy)});
  const double misfit = std::abs(e0 + g.dot(d) + 0.5 * d.dot(P * d) - e(d[0], d[1]));
  std::ostringstream where;
  where << "at displacement (" << dx[0] << ", " << dx[1] << ")";
  if (!(misfit <= 1e-9 * scale)) {
    throw std::domain_error("PositionEnergy: the energy is not quadratic in the momenta " +
                            where.str() + " (misfit " + format_number(misfit) + ")");
  }
  const Eigen::LLT<Eigen::Matrix2d> llt(P);
  if (llt.info() != Eigen::Success || !(P.determinant() > 0.0)) {
    throw std::domain_error("PositionEnergy: the energy is not convex in the momenta " +
                            where.str());
  }
  const Eigen::Vector2d shift = llt.solve(g);
  MomentumEllipse m;
  m.kinetic = energy_ - (e0 - 0.5 * g.dot(shift));
  if (!(m.kinetic > 0.0)) return std::nullopt;  // beyond the zero-velocity curve
  m.center = p0 - shift;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(P);
  m.axes = std::sqrt(2.0 * m.kinetic) * eig.operatorInverseSqrt();
  return m;
}

bool TransitRegionOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (rays < 3) return fail("rays must be >= 3, got " + format_number(rays));
  if (!(tolerance > 0.0) || !(tolerance < 0.1)) {
    return fail("tolerance must be in (0, 0.1), got " + format_number(tolerance));
  }
  if (!(search_half_width > 0.0) || !(search_half_width <= std::numbers::pi)) {
    return fail("search_half_width must be in (0, pi], got " + format_number(search_half_width));
  }
  if (max_widenings < 0) return fail("max_widenings must be >= 0");
  if (!(angle_tolerance >= 0.0)) return fail("angle_tolerance must be >= 0 (0: automatic)");
  if (max_brent_iterations < 1) return fail("max_brent_iterations must be >= 1");
  if (!(step > 0.0)) return fail("step must be > 0, got " + format_number(step));
  if (max_steps < 1) return fail("max_steps must be >= 1");
  if (threads < 0) return fail("threads must be >= 0");
  return true;
}

std::string TransitRegionSummary::BriefReport() const {
  std::ostringstream out;
  out << "transit region: " << rays_ok << "/" << rays << " rays (" << rays_redone << " redone), "
      << integrations << " integrations ("
      << (rays > 0 ? static_cast<double>(integrations) / rays : 0.0) << " per ray), " << undecided
      << " undecided, tolerance " << tolerance << ", " << threads << " threads, " << wall_seconds
      << " s";
  return out.str();
}

std::vector<Eigen::Vector2d> TransitRegion::points() const {
  std::vector<Eigen::Vector2d> out;
  for (const auto& r : rays) {
    if (r.ok) out.push_back(r.point);
  }
  return out;
}

TransitRegion configuration_transit_region(const DynamicalSystem& system, const Saddle& general,
                                           const NeckClassifier& neck, double energy,
                                           EnergyMode mode, const Ellipse2& reference,
                                           const TransitRegionOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) {
    throw std::invalid_argument("configuration_transit_region: " + error);
  }
  const auto start = std::chrono::steady_clock::now();
  const TwoDofSaddle saddle =
      detail::fixed_size_saddle(general, "configuration_transit_region", kPositionPlane);
  const PositionEnergy position_energy(system, general, energy, mode);
  const LinearTransitionBoundary linear(saddle.linearization, saddle.normal_form, energy);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(reference.shape);
  const RayContext ctx{
      neck,
      position_energy,
      saddle.state(),
      linear.functional(),
      reference.center,
      eig.operatorInverseSqrt(),
      options,
      options.angle_tolerance > 0.0 ? options.angle_tolerance : std::sqrt(options.tolerance)};

  TransitRegion result;
  result.rays.resize(static_cast<std::size_t>(options.rays));
  for (int k = 0; k < options.rays; ++k) {
    result.rays[static_cast<std::size_t>(k)].angle = 2.0 * std::numbers::pi * k / options.rays;
  }
  std::atomic<int> redone{0};
  const int threads = detail::parallel_for(options.rays, options.threads, [&](int k) {
    TransitRegionRay& ray = result.rays[static_cast<std::size_t>(k)];
    RayRun run(ctx, &ray);
    try {
      run.run();
      if (ray.ok) ray.velocity = system.vector_field(Eigen::VectorXd(ray.state)).head<2>();
    } catch (const Undecided& u) {
      ray.ok = false;
      ray.failure = u.message;
    } catch (const std::exception& e) {  // e.g. a collision: a failed ray, not a crash
      ray.ok = false;
      ray.failure = e.what();
    }
    redone += run.redone() > 0 && ray.ok ? 1 : 0;
  });

  TransitRegionSummary& s = result.summary;
  s.rays = options.rays;
  s.threads = threads;
  s.tolerance = options.tolerance;
  s.rays_redone = redone;
  for (const auto& r : result.rays) {
    s.integrations += r.integrations;
    s.undecided += r.undecided;
    (r.ok ? s.rays_ok : s.rays_failed) += 1;
  }
  s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace escape
