#include "escape/core/normal_form.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "escape/core/errors.hpp"
#include "escape/core/format.hpp"
#include "spectral_helpers.hpp"

namespace escape {
namespace {

using Complex = std::complex<double>;
using ComplexMatrix4 = Eigen::Matrix<Complex, 4, 4>;
using ComplexState = Eigen::Matrix<Complex, 4, 1>;

std::string format_eigenvalues(const Eigen::Matrix<Complex, 4, 1>& ev) {
  std::ostringstream out;
  out.precision(10);
  for (int i = 0; i < 4; ++i) {
    out << (i ? ", " : "") << ev[i].real() << (ev[i].imag() < 0 ? " - " : " + ")
        << std::abs(ev[i].imag()) << "i";
  }
  return out.str();
}

using spectral::null_vector;
using spectral::real_eigenvalue_resolution;
using spectral::real_part_from_damping;

// Phase convention for the eigenvector w of a complex eigenvalue: its component along the
// transverse position coordinate b is made real and positive; if that component vanishes,
// the component along the transverse momentum 2 + b is made purely imaginary with
// positive imaginary part.
ComplexState fix_phase(ComplexState w, int b) {
  const double scale = w.norm();
  if (std::abs(w[b]) > 1e-10 * scale) {
    w *= std::conj(w[b]) / std::abs(w[b]);
  } else {
    w *= Complex(0.0, 1.0) * std::conj(w[2 + b]) / std::abs(w[2 + b]);
  }
  return w;
}

double symplectic_product(const State& x, const State& y) {
  return x.dot(symplectic_matrix() * y);
}

struct SpectrumCounts {
  std::vector<int> real, imaginary, complex;
  bool has_zero = false;
};

SpectrumCounts classify(const Eigen::Matrix<Complex, 4, 1>& ev, double tol) {
  SpectrumCounts c;
  for (int i = 0; i < 4; ++i) {
    const bool re_zero = std::abs(ev[i].real()) <= tol;
    const bool im_zero = std::abs(ev[i].imag()) <= tol;
    if (re_zero && im_zero) {
      c.has_zero = true;
    } else if (im_zero) {
      c.real.push_back(i);
    } else if (re_zero) {
      c.imaginary.push_back(i);
    } else {
      c.complex.push_back(i);
    }
  }
  return c;
}

[[noreturn]] void reject(const std::string& what, const Eigen::Matrix<Complex, 4, 1>& ev) {
  throw SpectrumError("the equilibrium is not an index-1 saddle (saddle x center): " + what +
                      "; eigenvalues of M = J Hess H: " + format_eigenvalues(ev));
}

TwoDofDampedSpectrum damped_spectrum(const TwoDofLinearization& lin, int a, int b, double tol_rel,
                                     const SaddleNormalForm& nf) {
  TwoDofDampedSpectrum s;
  const Matrix4& A = lin.A;
  Eigen::EigenSolver<Matrix4> solver(A, false);
  const double tol = tol_rel * solver.eigenvalues().cwiseAbs().maxCoeff();

  // Real or complex by the spectrum tolerance; the sign of a real eigenvalue against its own
  // round-off (real_eigenvalue_resolution), that of a complex pair by the tolerance, unless
  // its real part is below it: then (a lightly damped centre) the real part is taken from
  // the damping itself (real_part_from_damping), so the type is continuous in the damping.
  Eigen::Matrix<Complex, 4, 1> ev = solver.eigenvalues();
  std::vector<int> unstable_real, stable_real, stable_complex, other;
  for (int i = 0; i < 4; ++i) {
    const bool real = std::abs(ev[i].imag()) <= tol;
    if (real) {
      const double zero = real_eigenvalue_resolution(A, ev[i].real());
      if (ev[i].real() > zero) {
        unstable_real.push_back(i);
      } else if (ev[i].real() < -zero) {
        stable_real.push_back(i);
      } else {
        other.push_back(i);
      }
      continue;
    }
    double zero = tol;
    if (std::abs(ev[i].real()) <= tol) {
      const spectral::DampedRealPart re = real_part_from_damping(A, lin.hessian, lin.D, ev[i]);
      ev[i].real(re.value);
      zero = re.resolution;
    }
    if (ev[i].real() < -zero) {
      stable_complex.push_back(i);
    } else {
      other.push_back(i);
    }
  }
  std::ostringstream text;
  text.precision(10);
  const bool conservative = lin.D.cwiseAbs().maxCoeff() == 0.0;
  if (conservative) {
    s.type = DampedSaddleType::kSaddleCenter;
  } else if (unstable_real.size() == 1 && other.empty() && !stable_real.empty()) {
    s.type =
        stable_complex.size() == 2 ? DampedSaddleType::kSaddleFocus : DampedSaddleType::kOverdamped;
  } else {
    s.type = DampedSaddleType::kNotSaddle;
    for (int i = 0; i < 4; ++i) s.eigenvalues[i] = ev[i];
    s.description =
        "not a saddle with one unstable direction; eigenvalues of A: " + format_eigenvalues(ev);
    return s;
  }

  if (conservative) {
    s.beta1 = s.beta2 = nf.lambda;
    s.omega_d = nf.omega_p;
    s.eigenvalues = nf.eigenvalues_M;
  } else {
    s.beta1 = ev[unstable_real[0]].real();
    std::sort(stable_real.begin(), stable_real.end(),
              [&](int i, int j) { return ev[i].real() < ev[j].real(); });
    s.beta2 = -ev[stable_real[0]].real();  // the fastest stable real direction
    s.eigenvalues[0] = s.beta1;
    s.eigenvalues[1] = -s.beta2;
    if (s.type == DampedSaddleType::kSaddleFocus) {
      const Complex mu =
          ev[stable_complex[0]].imag() > 0 ? ev[stable_complex[0]] : ev[stable_complex[1]];
      s.delta = -mu.real();
      s.omega_d = mu.imag();
      s.eigenvalues[2] = mu;
      s.eigenvalues[3] = std::conj(mu);
    } else {
      s.eigenvalues[2] = ev[stable_real[1]].real();
      s.eigenvalues[3] = ev[stable_real[2]].real();
    }
  }

  const Matrix4 identity = Matrix4::Identity();
  State u1 = null_vector(Matrix4(A - s.beta1 * identity));
  if (u1[a] < 0) u1 = -u1;
  State u2 = null_vector(Matrix4(A + s.beta2 * identity));
  if (u2[a] > 0) u2 = -u2;
  s.basis.col(0) = u1;
  s.basis.col(1) = u2;
  if (s.type == DampedSaddleType::kOverdamped) {
    s.basis.col(2) = null_vector(Matrix4(A - s.eigenvalues[2].real() * identity));
    s.basis.col(3) = null_vector(Matrix4(A - s.eigenvalues[3].real() * identity));
  } else {
    const ComplexMatrix4 shifted =
        A.cast<Complex>() - s.eigenvalues[2] * ComplexMatrix4::Identity();
    const ComplexState w = fix_phase(null_vector(shifted), b);
    s.basis.col(2) = w.real();
    s.basis.col(3) = w.imag();
  }
  const State n = null_vector(Matrix4((A - s.beta1 * identity).transpose()));
  s.unstable_left = n / n.dot(u1);
  const State m = null_vector(Matrix4((A + s.beta2 * identity).transpose()));
  s.stable_left = m / m.dot(u2);

  text << to_string(s.type) << ": beta1 = " << s.beta1 << ", -beta2 = " << -s.beta2;
  if (s.type == DampedSaddleType::kOverdamped) {
    text << ", node eigenvalues " << s.eigenvalues[2].real() << ", " << s.eigenvalues[3].real()
         << " (over-damped: the focus became a stable node)";
  } else {
    text << ", -delta +- i omega_d = " << -s.delta << " +- " << s.omega_d << "i";
  }
  if (s.type == DampedSaddleType::kSaddleFocus && s.delta >= s.beta2) {
    text << " (the focus decays at least as fast as the stable saddle direction)";
  }
  s.description = text.str();
  return s;
}

}  // namespace

std::string to_string(DampedSaddleType type) {
  switch (type) {
    case DampedSaddleType::kSaddleCenter:
      return "saddle x center";
    case DampedSaddleType::kSaddleFocus:
      return "saddle x focus";
    case DampedSaddleType::kOverdamped:
      return "saddle x node (over-damped)";
    case DampedSaddleType::kNotSaddle:
      return "not a saddle";
  }
  return "unknown";
}

bool NormalFormOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (neck_coordinate != 0 && neck_coordinate != 1) {
    return fail("neck_coordinate must be 0 or 1, got " + format_number(neck_coordinate));
  }
  if (!(spectrum_tolerance > 0.0 && spectrum_tolerance < 1.0)) {
    return fail("spectrum_tolerance must be in (0, 1)");
  }
  if (!(coupling_tolerance > 0.0)) return fail("coupling_tolerance must be > 0");
  return true;
}

Matrix4 standard_lambda(double lambda, double omega_p) {
  Matrix4 m = Matrix4::Zero();
  m(0, 0) = lambda;
  m(2, 2) = -lambda;
  m(1, 3) = omega_p;
  m(3, 1) = -omega_p;
  return m;
}

SaddleNormalForm compute_normal_form(const TwoDofLinearization& lin,
                                     const NormalFormOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) {
    throw std::invalid_argument("compute_normal_form: invalid options: " + error);
  }
  const int a = options.neck_coordinate;
  const int b = 1 - a;
  const Matrix4& M = lin.M;

  Eigen::EigenSolver<Matrix4> solver(M, false);
  const Eigen::Matrix<Complex, 4, 1> ev = solver.eigenvalues();
  const double scale = ev.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) reject("all eigenvalues vanish", ev);
  const double tol = options.spectrum_tolerance * scale;
  const SpectrumCounts counts = classify(ev, tol);
  if (counts.has_zero) reject("degenerate (zero eigenvalue)", ev);
  if (counts.complex.size() == 4) reject("complex saddle (a complex quartet)", ev);
  if (counts.imaginary.size() == 4) {
    reject("center x center (linearly stable; e.g. a gyroscopically stabilized saddle)", ev);
  }
  if (counts.real.size() == 4) reject("saddle x saddle (index 2)", ev);
  if (counts.real.size() != 2 || counts.imaginary.size() != 2) reject("unexpected spectrum", ev);

  SaddleNormalForm nf;
  nf.lambda = std::abs(ev[counts.real[0]].real());
  nf.omega_p = std::abs(ev[counts.imaginary[0]].imag());
  if (std::abs(std::abs(ev[counts.real[1]].real()) - nf.lambda) > tol ||
      std::abs(std::abs(ev[counts.imaginary[1]].imag()) - nf.omega_p) > tol) {
    reject("M is not Hamiltonian (eigenvalues not in +- pairs)", ev);
  }
  nf.eigenvalues_M = {Complex(nf.lambda, 0.0), Complex(-nf.lambda, 0.0), Complex(0.0, nf.omega_p),
                      Complex(0.0, -nf.omega_p)};

  const Matrix4 identity = Matrix4::Identity();
  State u_plus = null_vector(Matrix4(M - nf.lambda * identity));
  if (std::abs(u_plus[a]) < 1e-12) {
    throw std::invalid_argument(
        "compute_normal_form: the unstable eigenvector has no component along the neck "
        "coordinate " +
        format_number(a) + "; choose the other neck_coordinate");
  }
  if (u_plus[a] < 0) u_plus = -u_plus;
  State u_minus = null_vector(Matrix4(M + nf.lambda * identity));
  double d_lambda = symplectic_product(u_plus, u_minus);
  if (d_lambda < 0) {
    u_minus = -u_minus;
    d_lambda = -d_lambda;
  }

  const ComplexMatrix4 shifted =
      M.cast<Complex>() - Complex(0.0, nf.omega_p) * ComplexMatrix4::Identity();
  const ComplexState w = fix_phase(null_vector(shifted), b);
  const State u = w.real();
  const State v = w.imag();
  const double d_omega = symplectic_product(u, v);
  if (!(d_lambda > 1e-14) || !(std::abs(d_omega) > 1e-14 * v.squaredNorm())) {
    reject("degenerate eigenvectors (u+^T J u- = " + format_number(d_lambda) +
               ", u^T J v = " + format_number(d_omega) + ")",
           ev);
  }
  if (d_omega < 0) {
    reject("the center has negative Krein signature (u^T J v = " + format_number(d_omega) +
               " < 0), so H2 is not lambda q1 p1 + omega_p (q2^2 + p2^2)/2",
           ev);
  }
  const double s1 = std::sqrt(d_lambda);
  const double s2 = std::sqrt(d_omega);
  nf.C.col(0) = u_plus / s1;
  nf.C.col(1) = u / s2;
  nf.C.col(2) = u_minus / s1;
  nf.C.col(3) = v / s2;

  const Matrix4 J = symplectic_matrix();
  nf.C_inverse = -J * nf.C.transpose() * J;  // C^-1 = J^-1 C^T J for symplectic C
  nf.symplectic_error = (nf.C.transpose() * J * nf.C - J).cwiseAbs().maxCoeff();
  nf.Lambda = nf.C_inverse * M * nf.C;
  nf.Delta = nf.C_inverse * lin.D * nf.C;
  nf.normal_form_error = (nf.Lambda - standard_lambda(nf.lambda, nf.omega_p)).cwiseAbs().maxCoeff();

  const int saddle[2] = {0, 2};
  const int center[2] = {1, 3};
  for (int i : saddle) {
    for (int j : center) {
      nf.coupling_size =
          std::max({nf.coupling_size, std::abs(nf.Delta(i, j)), std::abs(nf.Delta(j, i))});
    }
  }
  const double delta_scale = nf.Delta.cwiseAbs().maxCoeff();
  nf.coupled = delta_scale > 0.0 && nf.coupling_size > options.coupling_tolerance * delta_scale;

  nf.damped = damped_spectrum(lin, a, b, options.spectrum_tolerance, nf);
  return nf;
}

}  // namespace escape
