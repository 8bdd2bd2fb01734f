#include "escape/manifolds/energy_section.hpp"

#include <cmath>
#include <stdexcept>

#include "escape/core/format.hpp"
#include "escape/core/transition_boundary.hpp"

namespace escape {

std::string to_string(EnergyMode mode) {
  return mode == EnergyMode::kFull ? "full" : "quadratic";
}

EnergyMode parse_energy_mode(const std::string& text) {
  if (text == "full") return EnergyMode::kFull;
  if (text == "quadratic") return EnergyMode::kQuadratic;
  throw std::invalid_argument("energy mode '" + text + "' is not one of: full, quadratic");
}

EnergySection::EnergySection(const DynamicalSystem& system, const Saddle& saddle,
                             const SectionPlane& plane, double energy, EnergyMode mode)
    : system_(system),
      saddle_(saddle),
      plane_(plane),
      energy_(energy),
      mode_(mode),
      saddle_energy_(system.hamiltonian(saddle.state())) {
  if (!(energy > 0.0) || !std::isfinite(energy)) {
    throw std::invalid_argument("EnergySection: the energy above the saddle must be > 0, got " +
                                format_number(energy));
  }
}

double EnergySection::energy_of(const State& z) const {
  if (mode_ == EnergyMode::kQuadratic) {
    return saddle_.linearization.quadratic_energy(z - saddle_.state());
  }
  return system_.hamiltonian(z) - saddle_energy_;
}

std::optional<State> EnergySection::state(double u, double v) const {
  const State& eq = saddle_.state();
  // The linear closure: exact in quadratic mode, the starting point in full mode.
  const auto linear = close_linear_energy(saddle_.linearization, plane_, u, v, energy_);
  if (mode_ == EnergyMode::kQuadratic) {
    if (!linear) return std::nullopt;
    return eq + *linear;
  }
  // Full mode: g(x) = H(z(x)) - H* - h along the closed momentum x. Mechanical
  // Hamiltonians are quadratic in the momenta, so a three-point fit gives both roots
  // exactly; Newton steps with the exact derivative dH/dp_j then remove round-off (and
  // make the closure correct for any smooth H).
  const int j = plane_.solved;
  auto z_of = [&](double x) { return State(eq + plane_.displacement_at(u, v, x)); };
  auto g = [&](double x) { return system_.hamiltonian(z_of(x)) - saddle_energy_ - energy_; };
  const double x0 = linear ? (*linear)[j] : 0.0;
  const double d = 1.0;
  const double gm = g(x0 - d), g0 = g(x0), gp = g(x0 + d);
  const double a = 0.5 * (gp - 2.0 * g0 + gm) / (d * d);
  const double b = 0.5 * (gp - gm) / d;
  if (!(a > 0.0) || !std::isfinite(a)) {
    throw std::invalid_argument("EnergySection: H is not convex in the closed momentum at (" +
                                format_number(u) + ", " + format_number(v) + ")");
  }
  const double disc = b * b - 4.0 * a * g0;
  if (disc < 0.0) return std::nullopt;
  const double toward = plane_.displacement > 0.0 ? -1.0 : 1.0;
  for (double root : {(-b + std::sqrt(disc)) / (2.0 * a), (-b - std::sqrt(disc)) / (2.0 * a)}) {
    double x = x0 + root;
    for (int k = 0; k < 4; ++k) {
      const State z = z_of(x);
      const double slope = system_.hamiltonian_gradient(z)[j];
      if (slope == 0.0) break;
      x -= g(x) / slope;
    }
    const State z = z_of(x);
    const double velocity = system_.vector_field(z)[plane_.coordinate];
    if (toward * velocity > 0.0 && std::abs(g(x)) <= 1e-12 * (std::abs(energy_) + 1.0)) return z;
  }
  return std::nullopt;
}

}  // namespace escape
