#include "escape/manifolds/energy_section.hpp"

#include <cmath>
#include <stdexcept>

#include "escape/core/format.hpp"
#include "escape/core/linear_section_trace.hpp"
#include "escape/core/transition_boundary.hpp"
#include "fixed_size_forms.hpp"

namespace escape {
namespace {

using Eigen::VectorXd;

// The full energy closed along the momentum j = N + fixed: g(s) = H(z(s)) - H* - h with
// z(s) = z* + dz, dz[j] = s (dz holds the section's other coordinates). Mechanical
// Hamiltonians are quadratic in the momenta, so a three-point fit about s0 (the linear
// closure's root, or 0) gives both roots exactly; Newton steps with the exact derivative
// dH/dp_j then remove round-off (and make the closure correct for any smooth H). On the
// fixed-size State in 2 DOF, VectorXd otherwise: the same arithmetic either way.
template <class Vec>
std::optional<Vec> close_full_energy(const DynamicalSystem& system, const Vec& eq, Vec dz, int j,
                                     double s0, int fixed, double displacement,
                                     double saddle_energy, double energy) {
  auto z_of = [&](double s) {
    dz[j] = s;
    return Vec(eq + dz);
  };
  auto g = [&](double s) { return system.hamiltonian(z_of(s)) - saddle_energy - energy; };
  const double d = 1.0;
  const double gm = g(s0 - d), g0 = g(s0), gp = g(s0 + d);
  const double a = 0.5 * (gp - 2.0 * g0 + gm) / (d * d);
  const double b = 0.5 * (gp - gm) / d;
  if (!(a > 0.0) || !std::isfinite(a)) {
    throw std::invalid_argument(
        "EnergySection: H is not convex in the closed momentum (second difference " +
        format_number(2.0 * a) + ")");
  }
  const double disc = b * b - 4.0 * a * g0;
  if (disc < 0.0) return std::nullopt;
  const double toward = displacement > 0.0 ? -1.0 : 1.0;
  for (double root : {(-b + std::sqrt(disc)) / (2.0 * a), (-b - std::sqrt(disc)) / (2.0 * a)}) {
    double s = s0 + root;
    for (int k = 0; k < 4; ++k) {
      const double slope = system.hamiltonian_gradient(z_of(s))[j];
      if (slope == 0.0) break;
      s -= g(s) / slope;
    }
    const Vec z = z_of(s);
    const double velocity = system.vector_field(z)[fixed];
    if (toward * velocity > 0.0 && std::abs(g(s)) <= 1e-12 * (std::abs(energy) + 1.0)) return z;
  }
  return std::nullopt;
}

void check_energy(double energy) {
  if (!(energy > 0.0) || !std::isfinite(energy)) {
    throw std::invalid_argument("EnergySection: the energy above the saddle must be > 0, got " +
                                format_number(energy));
  }
}

}  // namespace

std::string to_string(EnergyMode mode) {
  return mode == EnergyMode::kFull ? "full" : "quadratic";
}

EnergyMode parse_energy_mode(const std::string& text) {
  if (text == "full") return EnergyMode::kFull;
  if (text == "quadratic") return EnergyMode::kQuadratic;
  throw std::invalid_argument("energy mode '" + text + "' is not one of: full, quadratic");
}

EnergySection::EnergySection(const DynamicalSystem& system, const Saddle& saddle, int fixed,
                             double displacement, double energy, EnergyMode mode)
    : system_(system),
      linearization_(saddle.linearization),
      fixed_(fixed),
      displacement_(displacement),
      energy_(energy),
      mode_(mode),
      saddle_energy_(system.hamiltonian(saddle.state())) {
  check_energy(energy);
  linearization_.equilibrium = saddle.state();
  if (fixed < 0 || fixed >= saddle.degrees_of_freedom()) {
    throw std::invalid_argument("EnergySection: the fixed coordinate must be in [0, " +
                                format_number(saddle.degrees_of_freedom()) + "), got " +
                                format_number(fixed));
  }
  if (!std::isfinite(displacement)) {
    throw std::invalid_argument("EnergySection: the displacement must be finite, got " +
                                format_number(displacement));
  }
}

EnergySection::EnergySection(const DynamicalSystem& system, const Saddle& saddle,
                             const SectionPlane& plane, double energy, EnergyMode mode)
    : system_(system),
      linearization_2dof_(detail::fixed_size_saddle(saddle, "EnergySection",
                                                    "a section plane is a section",
                                                    " (give the section as a fixed coordinate "
                                                    "and a displacement)")
                              .linearization),
      plane_(plane),
      fixed_(plane.coordinate),
      displacement_(plane.displacement),
      energy_(energy),
      mode_(mode),
      saddle_energy_(system.hamiltonian(saddle.state())) {
  check_energy(energy);
  linearization_2dof_->equilibrium = saddle.state();
}

const SectionPlane& EnergySection::plane() const {
  if (!plane_) {
    throw std::logic_error(
        "EnergySection::plane: this section was built from its fixed coordinate (the form for "
        "any N), not from a 2-DOF SectionPlane");
  }
  return *plane_;
}

double EnergySection::energy_of(const Eigen::Ref<const VectorXd>& z) const {
  if (mode_ == EnergyMode::kQuadratic) {
    if (linearization_2dof_) {
      return linearization_2dof_->quadratic_energy(State(z) - linearization_2dof_->equilibrium);
    }
    return linearization_.quadratic_energy(z - linearization_.equilibrium);
  }
  return system_.hamiltonian(VectorXd(z)) - saddle_energy_;
}

std::optional<VectorXd> EnergySection::state(const VectorXd& x) const {
  if (linearization_2dof_) {
    if (x.size() != 2) {
      throw std::invalid_argument("EnergySection::state: 2 free coordinates expected, got " +
                                  format_number(static_cast<double>(x.size())));
    }
    const std::optional<State> z = state(x[0], x[1]);
    if (!z) return std::nullopt;
    return VectorXd(*z);
  }
  const VectorXd& eq = linearization_.equilibrium;
  const int n = static_cast<int>(eq.size() / 2);
  // The linear closure (it checks the size of x): exact in quadratic mode, the starting point
  // in full mode.
  const std::optional<VectorXd> linear = close_linear_energy(
      linearization_.hessian, linearization_.A, fixed_, displacement_, x, energy_);
  if (mode_ == EnergyMode::kQuadratic) {
    if (!linear) return std::nullopt;
    return VectorXd(eq + *linear);
  }
  const int j = n + fixed_;
  VectorXd dz = VectorXd::Zero(2 * n);
  int k = 0;
  for (int i = 0; i < 2 * n; ++i) {
    if (i != fixed_ && i != j) dz[i] = x[k++];
  }
  dz[fixed_] = displacement_;
  return close_full_energy(system_, eq, dz, j, linear ? (*linear)[j] : 0.0, fixed_, displacement_,
                           saddle_energy_, energy_);
}

std::optional<State> EnergySection::state(double u, double v) const {
  if (!linearization_2dof_) {
    throw std::logic_error(
        "EnergySection::state(u, v): this section was built from its fixed coordinate (the form "
        "for any N); give its 2N - 2 free coordinates as a vector");
  }
  const State& eq = linearization_2dof_->equilibrium;
  // The linear closure: exact in quadratic mode, the starting point in full mode.
  const auto linear = close_linear_energy(*linearization_2dof_, *plane_, u, v, energy_);
  if (mode_ == EnergyMode::kQuadratic) {
    if (!linear) return std::nullopt;
    return eq + *linear;
  }
  return close_full_energy<State>(system_, eq, plane_->displacement_at(u, v, 0.0), plane_->solved,
                                  linear ? (*linear)[plane_->solved] : 0.0, fixed_, displacement_,
                                  saddle_energy_, energy_);
}

}  // namespace escape
