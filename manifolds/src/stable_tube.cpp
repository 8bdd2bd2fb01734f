#include "escape/manifolds/stable_tube.hpp"

#include <Eigen/Eigenvalues>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "escape/core/format.hpp"
#include "escape/core/root_finding.hpp"
#include "state_space.hpp"

namespace escape {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

std::string format(double value) {
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

bool StableTubeOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& text) {
    if (error != nullptr) *error = text;
    return false;
  };
  if (!(displacement > 0.0) || !std::isfinite(displacement)) {
    return fail("displacement = " + format(displacement) + " must be positive and finite");
  }
  if (orbit_points < 8) {
    return fail("orbit_points = " + format_number(orbit_points) + " must be >= 8");
  }
  if (!(time_limit_periods > 0.0) || !std::isfinite(time_limit_periods)) {
    return fail("time_limit_periods = " + format(time_limit_periods) + " must be positive");
  }
  if (!(phase_tolerance > 0.0)) {
    return fail("phase_tolerance = " + format(phase_tolerance) + " must be positive");
  }
  if (max_ray_iterations < 1) {
    return fail("max_ray_iterations = " + format_number(max_ray_iterations) + " must be >= 1");
  }
  if (flow.method == FlowMethod::kBdf) {
    return fail("flow.method = bdf: the variational equations need another method");
  }
  return flow.IsValid(error);
}

std::string StableTubeSummary::BriefReport() const {
  std::ostringstream out;
  out << "stable tube: " << points_ok << "/" << points << " points, " << integrations
      << " integrations, max angle error " << max_angle_error << ", " << wall_seconds << " s";
  return out.str();
}

std::vector<Eigen::VectorXd> StableTubeTrace::curve() const {
  std::vector<Eigen::VectorXd> out;
  for (const auto& p : points) {
    if (p.ok) out.push_back(p.point);
  }
  return out;
}

namespace {

// The stable eigenvector of the monodromy (the real eigenvalue of smallest modulus, unit),
// carried backward along the orbit to the phases phi_k = k T / count (v_s grows backward: a
// stable propagation).
struct Globalized {
  double multiplier = 0.0;
  std::vector<double> phases;
  std::vector<Eigen::VectorXd> states;
  std::vector<Eigen::VectorXd> directions;
  int integrations = 0;
};

template <class S>
Globalized globalize(const typename S::System& system, const LyapunovOrbit& orbit, int count,
                     const FlowOptions& flow) {
  using Vector = typename S::Vector;
  using Matrix = typename S::Matrix;
  const Matrix monodromy = orbit.monodromy;
  Eigen::EigenSolver<Matrix> eig(monodromy, true);
  int k = 0;
  for (int i = 1; i < monodromy.rows(); ++i) {
    if (std::abs(eig.eigenvalues()[i]) < std::abs(eig.eigenvalues()[k])) k = i;
  }
  const std::complex<double> mu = eig.eigenvalues()[k];
  if (std::abs(mu.imag()) > 1e-9 || !(std::abs(mu.real()) < 0.5)) {
    throw std::invalid_argument("StableTube: the smallest multiplier (" + format(mu.real()) + ", " +
                                format(mu.imag()) +
                                ") is not a real stable multiplier 1 / lambda_u");
  }
  Globalized g;
  g.multiplier = mu.real();
  Vector v = eig.eigenvectors().col(k).real();
  v.normalize();
  const double period = orbit.period;
  Vector z = orbit.initial_state;
  for (int i = 0; i < count; ++i) {
    g.phases.push_back(period * i / count);
    g.states.push_back(z);
    g.directions.push_back(v);
    if (i + 1 == count) break;
    const typename S::Variational r =
        integrate_variational(system, z, v, -g.phases.back(), -period * (i + 1) / count, {}, flow);
    ++g.integrations;
    if (!r.flow.ok()) {
      throw std::runtime_error("StableTube: integration along the orbit failed: " + r.flow.message);
    }
    z = r.flow.z_final;
    v = r.tangents_final.col(0).normalized();
  }
  return g;
}

// The orbit point z(-phase) and the unit stable direction there, from the grid point at
// phase `from` (state z, direction v).
template <class S>
std::pair<typename S::Vector, typename S::Vector> carry(const typename S::System& system,
                                                        const typename S::Vector& z,
                                                        const typename S::Vector& v, double from,
                                                        double phase, const FlowOptions& flow) {
  using Vector = typename S::Vector;
  const typename S::Variational r = integrate_variational(system, z, v, -from, -phase, {}, flow);
  if (!r.flow.ok()) {
    throw std::runtime_error("StableTube::at: integration along the orbit failed: " +
                             r.flow.message);
  }
  return {r.flow.z_final, Vector(r.tangents_final.col(0).normalized())};
}

// What a crossing needs besides the orbit point and direction.
struct CrossingSetup {
  const Eigen::VectorXd& saddle_state;
  const Eigen::MatrixXd& to_normal;
  double hamiltonian;  // H(z0) of the orbit
  double time_limit;
  TubeSide side;
  double displacement;
  const FlowOptions& flow;
};

// The start point off z along v (energy-corrected) and its first backward crossing of
// {q_c = q_c* + d}.
template <class S>
void cross_section(const typename S::System& system, const CrossingSetup& setup,
                   const typename S::Vector& z, const typename S::Vector& v,
                   const SectionChoice& section, TubePoint* p) {
  using Vector = typename S::Vector;
  using Matrix = typename S::Matrix;
  const int dof = static_cast<int>(z.size()) / 2;
  // The branch: approach from the left means a displacement with q1 - p1 < 0.
  const Vector w = Matrix(setup.to_normal) * v;
  const double neck = w[0] - w[dof];
  const double wanted = setup.side == TubeSide::kLeft ? -1.0 : 1.0;
  const double sigma = neck * wanted >= 0.0 ? 1.0 : -1.0;
  Vector start = z + sigma * setup.displacement * v;
  // Back onto H = H(z0) (one gradient step; the energy error is O(eps^2)).
  const Vector grad = system.hamiltonian_gradient(start);
  start -= (system.hamiltonian(start) - setup.hamiltonian) / grad.squaredNorm() * grad;
  p->start = start;

  const int c = section.coordinate;
  const double value = setup.saddle_state[c] + section.displacement;
  const typename S::Event crossing{"section",
                                   [c, value](double, const Vector& s) { return s[c] - value; },
                                   EventDirection::kAny, true};
  const auto r = integrate(system, start, 0.0, -setup.time_limit, {crossing}, setup.flow);
  ++p->integrations;
  if (r.stop != FlowStop::kTerminalEvent) {
    p->failure = "no crossing of the section within " + format(setup.time_limit) + " backward (" +
                 r.message + ")";
    return;
  }
  p->crossing = r.z_final;
  p->flight_time = -r.t_final;
  // Forward in time the orbit must cross towards the orbit's side of the section.
  const double towards = setup.side == TubeSide::kLeft ? 1.0 : -1.0;
  if (system.vector_field(Vector(r.z_final))[c] * towards <= 0.0) {
    p->failure = "the first backward crossing moves away from the saddle";
    return;
  }
  // The free coordinates: the other positions, then their momenta.
  p->point.resize(2 * dof - 2);
  int j = 0;
  for (int i = 0; i < 2 * dof; ++i) {
    if (i == c || i == dof + c) continue;
    p->point[j++] = r.z_final[i] - setup.saddle_state[i];
  }
  p->ok = true;
}

}  // namespace

StableTube::StableTube(const DynamicalSystem& system, const Saddle& saddle,
                       const LyapunovOrbit& orbit, const StableTubeOptions& options)
    : system_(system),
      saddle_state_(saddle.state()),
      to_normal_(saddle.normal_form.C_inverse),
      orbit_(orbit),
      options_(options) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("StableTube: " + error);
  if (!system.is_conservative()) {
    throw std::invalid_argument("StableTube: the system is not conservative");
  }
  if (!(orbit.period > 0.0) || !orbit.initial_state.allFinite()) {
    throw std::invalid_argument(
        "StableTube: the orbit has no period (period = " + format(orbit.period) + ")");
  }
  const int n = system.state_dimension();
  if (orbit.initial_state.size() != n || orbit.monodromy.rows() != n ||
      orbit.monodromy.cols() != n || saddle_state_.size() != n || to_normal_.rows() != n) {
    throw std::invalid_argument("StableTube: the orbit (state dimension " +
                                format_number(static_cast<double>(orbit.initial_state.size())) +
                                ") and the saddle (" +
                                format_number(static_cast<double>(saddle_state_.size())) +
                                ") must have the system's " + format_number(n));
  }
  Globalized g = detail::with_state_space(system, [&](auto space, const auto& typed) {
    return globalize<decltype(space)>(typed, orbit, options.orbit_points, options.flow);
  });
  stable_multiplier_ = g.multiplier;
  phases_ = std::move(g.phases);
  states_ = std::move(g.states);
  directions_ = std::move(g.directions);
  globalization_integrations_ = g.integrations;
}

std::pair<Eigen::VectorXd, Eigen::VectorXd> StableTube::at(double phase) const {
  const double period = orbit_.period;
  if (!(phase >= 0.0) || !(phase <= period)) {
    throw std::invalid_argument("StableTube::at: phase " + format(phase) + " outside [0, " +
                                format(period) + "]");
  }
  const int n = options_.orbit_points;
  const int k = std::min(n - 1, static_cast<int>(std::floor(phase / period * n)));
  const std::size_t i = static_cast<std::size_t>(k);
  if (phase == phases_[i]) return {states_[i], directions_[i]};
  return detail::with_state_space(
      system_, [&](auto space, const auto& typed) -> std::pair<Eigen::VectorXd, Eigen::VectorXd> {
        using S = decltype(space);
        return carry<S>(typed, typename S::Vector(states_[i]), typename S::Vector(directions_[i]),
                        phases_[i], phase, options_.flow);
      });
}

TubePoint StableTube::point_at_phase(double phase, const SectionChoice& section) const {
  const int dof = system_.degrees_of_freedom();
  if (section.coordinate < 0 || section.coordinate >= dof || !std::isfinite(section.displacement)) {
    throw std::invalid_argument("StableTube: the section's coordinate " +
                                format_number(section.coordinate) +
                                " must be a position coordinate (0 .. " + format_number(dof - 1) +
                                ") and its displacement finite");
  }
  TubePoint p;
  p.phase = phase;
  const auto [z, v] = at(phase);
  const std::size_t k = std::min(
      static_cast<std::size_t>(phase / orbit_.period * options_.orbit_points), phases_.size() - 1);
  p.integrations = phase == phases_[k] ? 0 : 1;  // at(): a short integration off the grid
  const CrossingSetup setup{saddle_state_,      to_normal_,
                            orbit_.hamiltonian, options_.time_limit_periods * orbit_.period,
                            options_.side,      options_.displacement,
                            options_.flow};
  detail::with_state_space(system_, [&](auto space, const auto& typed) {
    using S = decltype(space);
    cross_section<S>(typed, setup, typename S::Vector(z), typename S::Vector(v), section, &p);
  });
  return p;
}

StableTubeTrace StableTube::trace(const SectionChoice& section) const {
  const auto start = Clock::now();
  StableTubeTrace out;
  for (double phase : phases_) {
    out.points.push_back(point_at_phase(phase, section));
    out.summary.integrations += out.points.back().integrations;
    out.summary.points_ok += out.points.back().ok ? 1 : 0;
  }
  out.summary.points = static_cast<int>(out.points.size());
  out.summary.integrations += globalization_integrations_;
  out.summary.wall_seconds = seconds_since(start);
  return out;
}

StableTubeTrace StableTube::trace_on_rays(const SectionChoice& section, const Ellipse2& reference,
                                          int rays,
                                          const std::optional<Eigen::Vector2d>& center) const {
  if (system_.degrees_of_freedom() != 2) {
    throw std::invalid_argument(
        "StableTube::trace_on_rays: rays in a plane need two free coordinates (N = 2); this "
        "system has N = " +
        format_number(system_.degrees_of_freedom()) + " (use trace)");
  }
  if (rays < 3) {
    throw std::invalid_argument("StableTube::trace_on_rays: rays = " + format_number(rays) +
                                " must be >= 3");
  }
  const auto start = Clock::now();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(reference.shape);
  const Eigen::Matrix2d to_unit = eig.operatorSqrt();
  const Eigen::Vector2d c = center.value_or(reference.center);
  auto angle_of = [&](const Eigen::VectorXd& point) {
    const Eigen::Vector2d w = to_unit * (point - c);
    return std::atan2(w[1], w[0]);
  };

  StableTubeTrace coarse = trace(section);
  StableTubeTrace out;
  out.summary.integrations = coarse.summary.integrations;
  if (coarse.summary.points_ok != coarse.summary.points) {
    for (const auto& p : coarse.points) {
      if (!p.ok) throw std::runtime_error("StableTube::trace_on_rays: " + p.failure);
    }
  }
  // Unwrapped angles of the coarse trace, closed by the first point at phase T.
  const int n = static_cast<int>(coarse.points.size());
  std::vector<double> unwrapped(static_cast<std::size_t>(n + 1));
  unwrapped[0] = angle_of(coarse.points[0].point);
  for (int k = 1; k <= n; ++k) {
    const double a = angle_of(coarse.points[static_cast<std::size_t>(k % n)].point);
    const double prev = unwrapped[static_cast<std::size_t>(k - 1)];
    unwrapped[static_cast<std::size_t>(k)] = prev + std::remainder(a - prev, kTwoPi);
  }
  const double winding = (unwrapped[static_cast<std::size_t>(n)] - unwrapped[0]) / kTwoPi;
  if (std::abs(std::abs(winding) - 1.0) > 1e-6) {
    throw std::runtime_error("StableTube::trace_on_rays: the trace winds " + format(winding) +
                             " times around the centre, not once");
  }
  const double period = orbit_.period;
  for (int j = 0; j < rays; ++j) {
    const double theta = kTwoPi * j / rays;
    // The coarse interval [phi_k, phi_k+1] whose angles bracket theta (mod 2 pi).
    int k = -1;
    double shifted = theta;
    for (int i = 0; i < n && k < 0; ++i) {
      const double a = unwrapped[static_cast<std::size_t>(i)];
      const double b = unwrapped[static_cast<std::size_t>(i + 1)];
      const double t = a + std::remainder(theta - a, kTwoPi);  // theta's copy nearest a
      if ((t - a) * (t - b) <= 0.0) {
        k = i;
        shifted = t;
      }
    }
    TubePoint point;
    point.angle = theta;
    if (k < 0) {
      point.failure = "no interval of the coarse trace brackets the ray";
      out.points.push_back(point);
      continue;
    }
    std::string failure;
    auto f = [&](double phase) {
      const TubePoint p = point_at_phase(phase, section);
      out.summary.integrations += p.integrations;
      if (!p.ok) {
        failure = p.failure;
        return std::numeric_limits<double>::quiet_NaN();  // stops the solver
      }
      point = p;
      return std::remainder(angle_of(p.point) - shifted, kTwoPi);
    };
    const double a = phases_[static_cast<std::size_t>(k)];
    const double b = k + 1 < n ? phases_[static_cast<std::size_t>(k + 1)] : period;
    const double fa = unwrapped[static_cast<std::size_t>(k)] - shifted;
    const double fb = unwrapped[static_cast<std::size_t>(k + 1)] - shifted;
    if (fa == 0.0 || fb == 0.0) {
      point = point_at_phase(fa == 0.0 ? a : b, section);
      out.summary.integrations += point.integrations;
    } else {
      RootOptions phase;
      phase.absolute_tolerance = options_.phase_tolerance * period;
      phase.relative_tolerance = 0.0;
      phase.max_iterations = options_.max_ray_iterations;
      const RootSummary root = find_root(f, a, b, fa, fb, phase);
      // The last evaluation is not always the best end of the bracket: evaluate its middle.
      const bool failed = root.stop == RootStop::kNonFiniteValue ||
                          std::isnan(f(0.5 * (root.bracket.lower + root.bracket.upper)));
      if (failed) {
        point = TubePoint();
        point.failure = failure;
      } else if (root.stop == RootStop::kMaxIterations) {
        point.ok = false;
        point.failure =
            "the phase solve did not converge in " + format_number(root.iterations) + " iterations";
      }
    }
    point.angle = theta;
    if (point.ok) {
      const double err = std::abs(std::remainder(angle_of(point.point) - theta, kTwoPi));
      out.summary.max_angle_error = std::max(out.summary.max_angle_error, err);
    }
    out.points.push_back(point);
  }
  out.summary.points = rays;
  for (const auto& p : out.points) out.summary.points_ok += p.ok ? 1 : 0;
  out.summary.wall_seconds = seconds_since(start);
  return out;
}

}  // namespace escape
