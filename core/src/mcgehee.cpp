#include "escape/core/mcgehee.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace escape {
namespace {

struct SphereFrame {
  double a;      // p1 - q1 on this sphere
  double scale;  // x1 = scale (q1 + p1)
};

// Normal-form point z of sphere coordinates (x1, q2, p2).
State normal_point(const SphereFrame& f, const Eigen::Vector3d& s) {
  const double sigma = s[0] / f.scale;  // q1 + p1
  return State(0.5 * (sigma - f.a), s[1], 0.5 * (sigma + f.a), s[2]);
}

// The circle {g . s + g0 = 0} on the sphere |s| = r, or nothing.
std::vector<Eigen::Vector3d> plane_circle(const Eigen::Vector3d& g, double g0, double r, int n) {
  std::vector<Eigen::Vector3d> out;
  const double gn = g.norm();
  if (!(gn > 0.0)) return out;
  const double d = -g0 / gn;  // signed distance of the plane from the center
  if (std::abs(d) >= r) return out;
  const Eigen::Vector3d normal = g / gn;
  Eigen::Vector3d e1 = normal.unitOrthogonal();
  const Eigen::Vector3d e2 = normal.cross(e1);
  const double rho = std::sqrt(r * r - d * d);
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * std::numbers::pi * k / n;
    out.push_back(d * normal + rho * (std::cos(t) * e1 + std::sin(t) * e2));
  }
  return out;
}

// Affine functional of the sphere coordinates equal to f . (C z(s)).
void affine_in_sphere(const State& f_normal, const SphereFrame& frame, Eigen::Vector3d* g,
                      double* g0) {
  // z(s) = (0.5 (x1/scale - a), q2, 0.5 (x1/scale + a), p2)
  *g = Eigen::Vector3d(0.5 * (f_normal[0] + f_normal[2]) / frame.scale, f_normal[1], f_normal[3]);
  *g0 = 0.5 * frame.a * (f_normal[2] - f_normal[0]);
}

}  // namespace

std::string to_string(McGeheeZone zone) {
  switch (zone) {
    case McGeheeZone::kTransitEntering:
      return "d+";
    case McGeheeZone::kTransitLeaving:
      return "d-";
    case McGeheeZone::kNonTransitEntering:
      return "r+";
    case McGeheeZone::kNonTransitLeaving:
      return "r-";
  }
  return "?";
}

State McGeheeSphere::state_of(const Eigen::Vector3d& point, const SaddleNormalForm& nf) const {
  const double scale = std::sqrt(nf.lambda / (2.0 * nf.omega_p));
  return nf.from_normal(normal_point({index == 1 ? c : -c, scale}, point));
}

std::vector<McGeheeSphere> mcgehee_spheres(const LinearTransitionBoundary& boundary,
                                           const McGeheeOptions& options) {
  const SaddleNormalForm& nf = boundary.normal_form();
  const double h = boundary.energy();
  const double c = options.c > 0.0 ? options.c : std::sqrt(h / nf.lambda);
  if (options.circle_points < 3 || options.latitudes < 2 || options.longitudes < 3) {
    throw std::invalid_argument("mcgehee_spheres: too few sample points");
  }
  const double scale = std::sqrt(nf.lambda / (2.0 * nf.omega_p));
  const LinearClassifier& classifier = boundary.classifier();
  // Functionals in normal-form coordinates: f . dz = (C^T f) . z.
  const State k1 = nf.C.transpose() * State(classifier.unstable_functional());
  const State k2 = nf.C.transpose() * State(classifier.stable_functional());
  // d/dt (p1 - q1) = (e3 - e1)^T C^-1 A C z.
  const State e31(-1.0, 0.0, 1.0, 0.0);
  const State tangency =
      (e31.transpose() * nf.C_inverse * boundary.linearization().A * nf.C).transpose();

  std::vector<McGeheeSphere> spheres;
  for (int index : {1, 2}) {
    McGeheeSphere sphere;
    sphere.index = index;
    sphere.c = c;
    const SphereFrame frame{index == 1 ? c : -c, scale};
    sphere.radius = std::sqrt(2.0 * (h + 0.25 * nf.lambda * c * c) / nf.omega_p);
    Eigen::Vector3d g;
    double g0 = 0.0;
    affine_in_sphere(k1, frame, &g, &g0);
    sphere.a_plus = plane_circle(g, g0, sphere.radius, options.circle_points);
    affine_in_sphere(k2, frame, &g, &g0);
    sphere.a_minus = plane_circle(g, g0, sphere.radius, options.circle_points);
    affine_in_sphere(tangency, frame, &g, &g0);
    sphere.b = plane_circle(g, g0, sphere.radius, options.circle_points);

    // Entering R means |p1 - q1| decreasing.
    const double inward = index == 1 ? -1.0 : 1.0;
    for (int i = 0; i < options.latitudes; ++i) {
      const double theta = std::numbers::pi * (i + 0.5) / options.latitudes;
      for (int j = 0; j < options.longitudes; ++j) {
        const double phi = 2.0 * std::numbers::pi * j / options.longitudes;
        const Eigen::Vector3d s =
            sphere.radius * Eigen::Vector3d(std::cos(theta), std::sin(theta) * std::cos(phi),
                                            std::sin(theta) * std::sin(phi));
        const State z = normal_point(frame, s);
        const State dz = nf.from_normal(z);
        const bool entering = inward * tangency.dot(z) > 0.0;
        const LinearOutcome outcome = classifier.classify(dz);
        const bool transit =
            outcome == LinearOutcome::kTransitRight || outcome == LinearOutcome::kTransitLeft;
        sphere.samples.push_back(s);
        sphere.sample_states.push_back(dz);
        sphere.zones.push_back(
            transit
                ? (entering ? McGeheeZone::kTransitEntering : McGeheeZone::kTransitLeaving)
                : (entering ? McGeheeZone::kNonTransitEntering : McGeheeZone::kNonTransitLeaving));
      }
    }
    spheres.push_back(std::move(sphere));
  }
  return spheres;
}

}  // namespace escape
