#include "escape/core/models/pcr3bp.hpp"

#include <boost/math/tools/roots.hpp>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace escape {
namespace {

std::string format(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

// dU/dx on the x-axis.
double axis_force(double mu, double x) {
  const double d1 = x + mu, d2 = x - 1.0 + mu;
  return -x + (1.0 - mu) * d1 / std::pow(std::abs(d1), 3) + mu * d2 / std::pow(std::abs(d2), 3);
}

}  // namespace

namespace pcr3bp_detail {
void throw_collision(int primary, double x, double y, double distance) {
  throw CollisionError("pcr3bp: collision with primary m" + std::to_string(primary) +
                       " at (x, y) = (" + format(x) + ", " + format(y) + "): distance " +
                       format(distance) + " < " + format(Pcr3bp::kCollisionDistance) +
                       "; the Hamiltonian is singular there");
}
}  // namespace pcr3bp_detail

std::string to_string(Pcr3bpDrag drag) {
  switch (drag) {
    case Pcr3bpDrag::kNone:
      return "none";
    case Pcr3bpDrag::kInternal:
      return "internal";
    case Pcr3bpDrag::kExternal:
      return "external";
  }
  return "unknown";
}

void Pcr3bpParameters::validate() const {
  if (!std::isfinite(mu) || !(mu > 0.0 && mu <= 0.5)) {
    throw std::invalid_argument("pcr3bp: mass parameter mu must be in (0, 1/2], got " + format(mu));
  }
  if (!std::isfinite(c_h) || c_h < 0.0) {
    throw std::invalid_argument("pcr3bp: drag coefficient c_h must be finite and >= 0, got " +
                                format(c_h));
  }
  if (drag == Pcr3bpDrag::kNone && c_h != 0.0) {
    throw std::invalid_argument("pcr3bp: c_h = " + format(c_h) +
                                " was given with drag = none; choose drag = internal or external");
  }
}

std::vector<ParameterSpec> Pcr3bpParameters::specs() {
  const Pcr3bpParameters d;
  return {
      {"mu",
       d.mu,
       "1",
       "mass parameter m2 / (m1 + m2), 0 < mu <= 1/2 (default Sun-Jupiter 9.537e-4)",
       {}},
      {"preset",
       std::string("custom"),
       "",
       "custom: use mu as given; sun-jupiter (mu = 9.537e-4) or earth-moon (mu = 0.01215) set "
       "mu (an explicit different mu is rejected)",
       {"custom", "sun-jupiter", "earth-moon"}},
      {"drag",
       std::string("none"),
       "",
       "none; internal: -c_h times the velocity in the rotating frame; external: -c_h times the "
       "inertial velocity (moves L1, L2, L3)",
       {"none", "internal", "external"}},
      {"c_h", d.c_h, "1", "non-dimensional linear drag coefficient", {}},
  };
}

Pcr3bpParameters Pcr3bpParameters::from(const ParameterValues& values) {
  Pcr3bpParameters p;
  p.mu = values.real("mu");
  const std::string& preset = values.choice("preset");
  if (preset != "custom") {
    const double preset_mu = preset == "sun-jupiter" ? kSunJupiterMu : kEarthMoonMu;
    const double default_mu = Pcr3bpParameters().mu;
    if (p.mu != default_mu && p.mu != preset_mu) {
      throw std::invalid_argument("pcr3bp: preset = " + preset + " sets mu = " + format(preset_mu) +
                                  ", but mu = " + format(p.mu) +
                                  " was also given; use preset = custom for another mu");
    }
    p.mu = preset_mu;
  }
  const std::string& drag = values.choice("drag");
  p.drag = drag == "internal"   ? Pcr3bpDrag::kInternal
           : drag == "external" ? Pcr3bpDrag::kExternal
                                : Pcr3bpDrag::kNone;
  p.c_h = values.real("c_h");
  return p;
}

Pcr3bp::Pcr3bp(const Pcr3bpParameters& parameters) : parameters_(parameters) {
  parameters_.validate();
}

double Pcr3bp::collinear_point(double mu, int which) {
  if (!(mu > 0.0 && mu <= 0.5)) {
    throw std::invalid_argument("pcr3bp: mass parameter mu must be in (0, 1/2], got " + format(mu));
  }
  // On the x-axis, -dU/dx = x - (1 - mu)(x + mu)/r1^3 - mu (x - 1 + mu)/r2^3 has the
  // derivative 1 + 2 (1 - mu)/r1^3 + 2 mu/r2^3 > 0 and runs from -inf to +inf on each of
  // the three intervals separated by the primaries: exactly one root in each.
  const double gap = 1e-9;
  double lo = 0.0, hi = 0.0;
  switch (which) {
    case 1:
      lo = -mu + gap;
      hi = 1.0 - mu - gap;
      break;
    case 2:
      lo = 1.0 - mu + gap;
      hi = 2.0;
      break;
    case 3:
      lo = -2.0;
      hi = -mu - gap;
      break;
    default:
      throw std::invalid_argument("pcr3bp: collinear points are L1, L2, L3 (1..3), got " +
                                  std::to_string(which));
  }
  auto f = [mu](double x) { return -axis_force(mu, x); };
  boost::math::tools::eps_tolerance<double> tolerance(52);
  std::uintmax_t iterations = 200;
  const auto bracket = boost::math::tools::toms748_solve(f, lo, hi, tolerance, iterations);
  return 0.5 * (bracket.first + bracket.second);
}

State Pcr3bp::lagrange_point(double mu, int which) {
  double x = 0.0, y = 0.0;
  if (which >= 1 && which <= 3) {
    x = collinear_point(mu, which);
  } else if (which == 4 || which == 5) {
    x = 0.5 - mu;
    y = (which == 4 ? 1.0 : -1.0) * std::sqrt(3.0) / 2.0;
  } else {
    throw std::invalid_argument("pcr3bp: Lagrange points are L1..L5, got L" +
                                std::to_string(which));
  }
  State z;
  z << x, y, -y, x;
  return z;
}

double Pcr3bp::mu_bar(double mu, double x_e) {
  return mu * std::pow(std::abs(x_e - 1.0 + mu), -3) +
         (1.0 - mu) * std::pow(std::abs(x_e + mu), -3);
}

Pcr3bpQuadraticCoefficients Pcr3bp::quadratic_coefficients(double mu, double x_e, double y_e) {
  if (!(mu > 0.0 && mu <= 0.5)) {
    throw std::invalid_argument("pcr3bp: mass parameter mu must be in (0, 1/2], got " + format(mu));
  }
  if (!std::isfinite(x_e) || !std::isfinite(y_e)) {
    throw std::invalid_argument("pcr3bp: quadratic_coefficients needs a finite position, got (" +
                                format(x_e) + ", " + format(y_e) + ")");
  }
  const double d1 = x_e + mu, d2 = x_e - 1.0 + mu;
  const double r1_squared = d1 * d1 + y_e * y_e, r2_squared = d2 * d2 + y_e * y_e;
  check_collision(1, x_e, y_e, r1_squared);
  check_collision(2, x_e, y_e, r2_squared);
  // U = -(x^2 + y^2)/2 - m1/r1 - m2/r2: U_ij = -delta_ij + sum_k m_k (delta_ij / r_k^3
  // - 3 d_ki d_kj / r_k^5), with d_k the offsets from primary k.
  const double r1 = std::sqrt(r1_squared), r2 = std::sqrt(r2_squared);
  const double a3 = (1.0 - mu) / (r1_squared * r1), b3 = mu / (r2_squared * r2);
  const double a5 = 3.0 * a3 / r1_squared, b5 = 3.0 * b3 / r2_squared;
  const double u_xx = -1.0 + a3 + b3 - a5 * d1 * d1 - b5 * d2 * d2;
  const double u_xy = -(a5 * d1 + b5 * d2) * y_e;
  const double u_yy = -1.0 + a3 + b3 - (a5 + b5) * y_e * y_e;
  return {-u_xx - 1.0, -u_xy, -u_yy - 1.0};
}

}  // namespace escape
