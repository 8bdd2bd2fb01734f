#include "escape/core/symplectic_normal_form.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "escape/core/errors.hpp"
#include "escape/core/format.hpp"
#include "escape/core/linearization.hpp"
#include "escape/core/normal_form.hpp"
#include "spectral_helpers.hpp"

namespace escape {
namespace {

using Complex = std::complex<double>;
using Eigen::Index;
using Eigen::MatrixXcd;
using Eigen::MatrixXd;
using Eigen::VectorXcd;
using Eigen::VectorXd;

constexpr int kInverseIterations = 3;

std::string format_eigenvalues(const VectorXcd& ev) {
  std::ostringstream out;
  for (Index i = 0; i < ev.size(); ++i) {
    out << (i ? ", " : "") << format_number(ev[i].real()) << (ev[i].imag() < 0 ? " - " : " + ")
        << format_number(std::abs(ev[i].imag())) << "i";
  }
  return out.str();
}

[[noreturn]] void reject(const std::string& what, const VectorXcd& ev) {
  throw SpectrumError("the equilibrium is not an index-1 saddle (saddle x center^(N-1)): " + what +
                      "; eigenvalues of M = J Hess H: " + format_eigenvalues(ev));
}

using spectral::null_vector;
using spectral::real_eigenvalue_resolution;
using spectral::real_part_from_damping;

// An orthonormal basis of the invariant subspace of M for the m eigenvalues nearest to
// `shift`: the m smallest right singular vectors of M - shift, refined by block inverse
// iteration (the singular vectors alone are off by the cluster's spread over the gap).
MatrixXcd invariant_subspace(const MatrixXd& M, Complex shift, Index m) {
  const Index n = M.rows();
  const MatrixXcd Mc = M.cast<Complex>();
  const MatrixXcd shifted = Mc - shift * MatrixXcd::Identity(n, n);
  Eigen::JacobiSVD<MatrixXcd> svd(shifted, Eigen::ComputeFullV);
  MatrixXcd X = svd.matrixV().rightCols(m);
  // A shift exactly at an eigenvalue would make the solve singular: move it off by a
  // multiple of the round-off of M (the iteration converges as well from there).
  const double offset = 1e3 * std::numeric_limits<double>::epsilon() * M.cwiseAbs().maxCoeff();
  const Eigen::PartialPivLU<MatrixXcd> lu(shifted -
                                          Complex(offset, offset) * MatrixXcd::Identity(n, n));
  for (int k = 0; k < kInverseIterations; ++k) {
    X = lu.solve(X);
    Eigen::HouseholderQR<MatrixXcd> qr(X);
    X = qr.householderQ() * MatrixXcd::Identity(n, m);
  }
  return X;
}

// The phase convention of a mode alone in its cluster (see the header).
VectorXcd fix_phase(VectorXcd w, int dof, int neck) {
  int best = -1;
  for (int j = 0; j < dof; ++j) {
    if (j != neck && (best < 0 || std::abs(w[j]) > std::abs(w[best]))) best = j;
  }
  const double scale = w.norm();
  if (best >= 0 && std::abs(w[best]) > 1e-10 * scale) {
    w *= std::conj(w[best]) / std::abs(w[best]);
    return w;
  }
  int momentum = -1;  // no transverse position component: a transverse momentum, imaginary
  for (int j = 0; j < dof; ++j) {
    if (j != neck && (momentum < 0 || std::abs(w[dof + j]) > std::abs(w[dof + momentum]))) {
      momentum = j;
    }
  }
  if (momentum >= 0 && std::abs(w[dof + momentum]) > 0.0) {
    w *= Complex(0.0, 1.0) * std::conj(w[dof + momentum]) / std::abs(w[dof + momentum]);
  }
  return w;
}

// " x name" or " x name^count" (nothing for count 0).
std::string power(const std::string& name, int count) {
  std::ostringstream out;
  if (count > 0) out << " x " << name;
  if (count > 1) out << '^' << count;
  return out.str();
}

DampedSpectrum damped_spectrum(const MatrixXd& M, const MatrixXd& D, int neck, double tol_rel) {
  DampedSpectrum s;
  s.damped = D.cwiseAbs().maxCoeff() > 0.0;
  const MatrixXd A = M + D;
  VectorXcd ev = Eigen::EigenSolver<MatrixXd>(A, false).eigenvalues();
  const double tol = tol_rel * ev.cwiseAbs().maxCoeff();
  const int dof = static_cast<int>(M.rows() / 2);
  // Real or complex by the tolerance; the sign of a real eigenvalue against its own round-off,
  // that of a complex one by the tolerance, unless its real part is below it: then (a lightly
  // damped centre) the real part comes from the damping itself, with Hess H = -J M.
  const MatrixXd hessian = -symplectic_matrix(dof) * M;
  std::vector<double> unstable;
  int other = 0;
  for (Index i = 0; i < ev.size(); ++i) {
    const bool real = std::abs(ev[i].imag()) <= tol;
    double zero = real ? real_eigenvalue_resolution(A, ev[i].real()) : tol;
    if (!real && s.damped && std::abs(ev[i].real()) <= tol) {
      const spectral::DampedRealPart re = real_part_from_damping(A, hessian, D, ev[i]);
      ev[i].real(re.value);
      zero = re.resolution;
    }
    if (real && ev[i].real() > zero) {
      unstable.push_back(ev[i].real());
    } else if (real && ev[i].real() < -zero) {
      s.stable_real.push_back(ev[i].real());
    } else if (!real && ev[i].real() < -zero) {
      if (ev[i].imag() > 0.0) s.foci.push_back(ev[i]);
    } else {
      ++other;
    }
  }
  if (!s.damped) {
    s.saddle = true;
    s.description = "saddle" + power("center", dof - 1);
  } else if (unstable.size() != 1 || other != 0) {
    s.description =
        "not a saddle with one unstable direction; eigenvalues of A: " + format_eigenvalues(ev);
    s.foci.clear();
    s.stable_real.clear();
    return s;
  } else {
    s.saddle = true;
    std::sort(s.stable_real.begin(), s.stable_real.end());
    std::sort(s.foci.begin(), s.foci.end(),
              [](Complex a, Complex b) { return a.real() > b.real(); });
    // One stable real eigenvalue is beta1's partner (the damped -lambda); the other real
    // ones come in pairs, a node in place of a centre plane's focus.
    s.description = "saddle" + power("node", (static_cast<int>(s.stable_real.size()) - 1) / 2) +
                    power("focus", static_cast<int>(s.foci.size()));
  }
  s.beta1 = s.damped ? unstable[0] : 0.0;
  const MatrixXd I = MatrixXd::Identity(A.rows(), A.cols());
  if (s.damped) {
    s.unstable = null_vector(A - s.beta1 * I);
    if (s.unstable[neck] < 0) s.unstable = -s.unstable;
    const VectorXd n = null_vector(MatrixXd((A - s.beta1 * I).transpose()));
    s.unstable_left = n / n.dot(s.unstable);
    s.beta2 = -s.stable_real.front();
    s.stable = null_vector(A + s.beta2 * I);
    if (s.stable[neck] > 0) s.stable = -s.stable;
    const VectorXd m = null_vector(MatrixXd((A + s.beta2 * I).transpose()));
    s.stable_left = m / m.dot(s.stable);
  }
  return s;
}

// The damped spectrum of A = M + D into nf; without damping its rates and directions are the
// saddle's own, from C (u1 = C e_0, u2 = C e_N, normalized).
void set_damped_spectrum(const MatrixXd& M, const MatrixXd& D,
                         const SymplecticNormalFormOptions& options, SymplecticNormalForm* nf) {
  const int dof = nf->degrees_of_freedom;
  nf->damped = damped_spectrum(M, D, options.neck_coordinate, options.spectrum_tolerance);
  if (nf->damped.damped) return;
  const MatrixXd J = symplectic_matrix(dof);
  nf->damped.beta1 = nf->lambda;
  nf->damped.unstable = nf->C.col(0).normalized();
  nf->damped.unstable_left = (J * nf->C.col(dof)) * nf->C.col(0).norm();  // n . u1 = 1
  // p1 = (C^-1 dz)_N = -(J C e_0) . dz: the coefficient of C e_N, scaled to its unit vector.
  nf->damped.beta2 = nf->lambda;
  nf->damped.stable = nf->C.col(dof).normalized();
  nf->damped.stable_left = -(J * nf->C.col(0)) * nf->C.col(dof).norm();
}

// N = 2 by the fixed-size construction of normal_form.hpp, so that a 2-DOF model gets the
// same numbers bit for bit from either layer (the two constructions agree to round-off only,
// and a boundary solved to 1e-10 would inherit that difference at its tolerance). Empty where
// that construction refuses the saddle (e.g. a centre of negative Krein signature, which the
// general construction accepts) or its damped spectrum is not a saddle's: the general
// construction then decides and words the refusal.
std::optional<SymplecticNormalForm> two_dof_normal_form(
    const MatrixXd& M, const MatrixXd& D, const SymplecticNormalFormOptions& options) {
  TwoDofLinearization lin;
  lin.M = M;
  lin.D = D;
  lin.A = lin.M + lin.D;
  lin.hessian = -symplectic_matrix(2) * M;  // exact: J has entries 0 and +-1
  NormalFormOptions two;
  two.neck_coordinate = options.neck_coordinate;
  two.spectrum_tolerance = options.spectrum_tolerance;
  two.coupling_tolerance = options.coupling_tolerance;
  SaddleNormalForm f;
  try {
    f = compute_normal_form(lin, two);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  const bool damped = D.cwiseAbs().maxCoeff() > 0.0;
  if (damped && f.damped.type == DampedSaddleType::kNotSaddle) return std::nullopt;
  SymplecticNormalForm nf;
  nf.degrees_of_freedom = 2;
  nf.lambda = f.lambda;
  nf.omegas = {f.omega_p};
  nf.krein_signs = {1};
  nf.clusters = {0};
  nf.C = f.C;
  nf.C_inverse = f.C_inverse;
  nf.Lambda = f.Lambda;
  nf.Delta = f.Delta;
  nf.eigenvalues_M = Eigen::Map<const VectorXcd>(f.eigenvalues_M.data(), 4);
  nf.symplectic_error = f.symplectic_error;
  nf.normal_form_error = f.normal_form_error;
  nf.coupling = VectorXd::Zero(2);
  nf.coupling[1] = f.coupling_size;
  if (f.coupled) nf.coupled_centers = {1};
  nf.coupling_size = f.coupling_size;
  nf.coupled = f.coupled;
  if (!damped) {
    set_damped_spectrum(M, D, options, &nf);
    return nf;
  }
  const TwoDofDampedSpectrum& d = f.damped;
  DampedSpectrum& s = nf.damped;
  s.saddle = true;
  s.damped = true;
  s.beta1 = d.beta1;
  s.beta2 = d.beta2;
  s.stable_real = {-d.beta2};
  if (d.type == DampedSaddleType::kOverdamped) {
    s.stable_real.push_back(d.eigenvalues[2].real());
    s.stable_real.push_back(d.eigenvalues[3].real());
  } else {
    s.foci = {d.eigenvalues[2]};  // -delta + i omega_d
  }
  s.unstable = d.basis.col(0);
  s.unstable_left = d.unstable_left;
  s.stable = d.basis.col(1);
  s.stable_left = d.stable_left;
  s.description = "saddle" + power("node", (static_cast<int>(s.stable_real.size()) - 1) / 2) +
                  power("focus", static_cast<int>(s.foci.size()));
  return nf;
}
}  // namespace

bool SymplecticNormalFormOptions::IsValid(std::string* error) const {
  const auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (neck_coordinate < 0) {
    return fail("neck_coordinate must be >= 0, got " + format_number(neck_coordinate));
  }
  if (!(spectrum_tolerance > 0.0 && spectrum_tolerance < 1.0)) {
    return fail("spectrum_tolerance must be in (0, 1), got " + format_number(spectrum_tolerance));
  }
  if (!(cluster_tolerance >= 0.0 && cluster_tolerance < 1.0)) {
    return fail("cluster_tolerance must be in [0, 1), got " + format_number(cluster_tolerance));
  }
  if (!(coupling_tolerance > 0.0)) {
    return fail("coupling_tolerance must be > 0, got " + format_number(coupling_tolerance));
  }
  return true;
}

MatrixXd symplectic_matrix(int degrees_of_freedom) {
  if (degrees_of_freedom < 1) {
    throw std::invalid_argument("symplectic_matrix: degrees_of_freedom must be >= 1, got " +
                                format_number(degrees_of_freedom));
  }
  const int n = degrees_of_freedom;
  MatrixXd j = MatrixXd::Zero(2 * n, 2 * n);
  j.topRightCorner(n, n).setIdentity();
  j.bottomLeftCorner(n, n) = -MatrixXd::Identity(n, n);
  return j;
}

MatrixXd standard_normal_form_matrix(double lambda, const std::vector<double>& omegas,
                                     const std::vector<int>& krein_signs) {
  if (omegas.size() != krein_signs.size()) {
    throw std::invalid_argument(
        "standard_normal_form_matrix: " + format_number(static_cast<double>(omegas.size())) +
        " omegas but " + format_number(static_cast<double>(krein_signs.size())) + " Krein signs");
  }
  const Index n = static_cast<Index>(omegas.size()) + 1;
  MatrixXd m = MatrixXd::Zero(2 * n, 2 * n);
  m(0, 0) = lambda;
  m(n, n) = -lambda;
  for (Index k = 1; k < n; ++k) {
    const double w = krein_signs[k - 1] * omegas[k - 1];
    m(k, n + k) = w;  // q_k' = dH2/dp_k = sigma omega p_k
    m(n + k, k) = -w;
  }
  return m;
}

SymplecticNormalForm symplectic_normal_form(const MatrixXd& M, const MatrixXd& D,
                                            const SymplecticNormalFormOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) {
    throw std::invalid_argument("symplectic_normal_form: invalid options: " + error);
  }
  if (M.rows() != M.cols() || M.rows() % 2 != 0 || M.rows() < 4) {
    throw std::invalid_argument("symplectic_normal_form: M must be square of even size >= 4, got " +
                                format_number(static_cast<double>(M.rows())) + " x " +
                                format_number(static_cast<double>(M.cols())));
  }
  if (D.rows() != M.rows() || D.cols() != M.cols()) {
    throw std::invalid_argument("symplectic_normal_form: D must have the size of M (" +
                                format_number(static_cast<double>(M.rows())) + "), got " +
                                format_number(static_cast<double>(D.rows())) + " x " +
                                format_number(static_cast<double>(D.cols())));
  }
  if (!M.allFinite() || !D.allFinite()) {
    throw std::invalid_argument("symplectic_normal_form: M and D must be finite");
  }
  const int dof = static_cast<int>(M.rows() / 2);
  const int neck = options.neck_coordinate;
  if (neck >= dof) {
    throw std::invalid_argument("symplectic_normal_form: neck_coordinate must be < " +
                                format_number(dof) + ", got " + format_number(neck));
  }
  if (dof == 2) {
    if (std::optional<SymplecticNormalForm> nf = two_dof_normal_form(M, D, options)) {
      nf->options = options;
      return *nf;
    }
  }

  const VectorXcd ev = Eigen::EigenSolver<MatrixXd>(M, false).eigenvalues();
  const double scale = ev.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) reject("all eigenvalues vanish", ev);
  const double tol = options.spectrum_tolerance * scale;
  std::vector<double> real, frequencies;
  int negative_frequencies = 0;
  for (Index i = 0; i < ev.size(); ++i) {
    const bool re_zero = std::abs(ev[i].real()) <= tol;
    const bool im_zero = std::abs(ev[i].imag()) <= tol;
    if (re_zero && im_zero) reject("degenerate (zero eigenvalue)", ev);
    if (!re_zero && !im_zero) reject("complex eigenvalues off both axes (a complex quartet)", ev);
    if (im_zero) {
      real.push_back(ev[i].real());
    } else if (ev[i].imag() > 0.0) {
      frequencies.push_back(ev[i].imag());
    } else {
      ++negative_frequencies;
    }
  }
  if (real.size() != 2) {
    reject(format_number(static_cast<double>(real.size())) +
               " real eigenvalues where an index-1 saddle has 2",
           ev);
  }
  std::sort(real.begin(), real.end());
  std::sort(frequencies.begin(), frequencies.end());
  SymplecticNormalForm nf;
  nf.degrees_of_freedom = dof;
  nf.lambda = 0.5 * (real[1] - real[0]);
  if (!(real[0] < 0.0 && real[1] > 0.0) || std::abs(real[0] + real[1]) > tol ||
      negative_frequencies != static_cast<int>(frequencies.size())) {
    reject("M is not Hamiltonian (eigenvalues not in +- pairs)", ev);
  }

  // Clusters of (nearly) equal frequencies.
  const double cluster_gap = options.cluster_tolerance * scale;
  std::vector<std::vector<int>> clusters;
  for (int k = 0; k < static_cast<int>(frequencies.size()); ++k) {
    if (clusters.empty() || frequencies[k] - frequencies[clusters.back().back()] > cluster_gap) {
      clusters.emplace_back();
    }
    clusters.back().push_back(k);
  }

  const Index n2 = 2 * dof;
  const MatrixXd J = symplectic_matrix(dof);
  const MatrixXd I = MatrixXd::Identity(n2, n2);
  VectorXd u_plus = null_vector(M - nf.lambda * I);
  if (std::abs(u_plus[neck]) < 1e-12) {
    throw std::invalid_argument(
        "symplectic_normal_form: the unstable eigenvector has no component along the neck "
        "coordinate " +
        format_number(neck) + "; choose another neck_coordinate");
  }
  if (u_plus[neck] < 0) u_plus = -u_plus;
  VectorXd u_minus = null_vector(M + nf.lambda * I);
  double d_lambda = u_plus.dot(J * u_minus);
  if (d_lambda < 0) {
    u_minus = -u_minus;
    d_lambda = -d_lambda;
  }
  if (!(d_lambda > 1e-14)) {
    reject("degenerate saddle eigenvectors (u+^T J u- = " + format_number(d_lambda) + ")", ev);
  }
  nf.C = MatrixXd::Zero(n2, n2);
  nf.C.col(0) = u_plus / std::sqrt(d_lambda);
  nf.C.col(dof) = u_minus / std::sqrt(d_lambda);

  int column = 1;
  for (int c = 0; c < static_cast<int>(clusters.size()); ++c) {
    const std::vector<int>& members = clusters[c];
    const Index m = static_cast<Index>(members.size());
    double mean = 0.0;
    for (int k : members) mean += frequencies[k] / static_cast<double>(m);
    const MatrixXcd W = invariant_subspace(M, Complex(0.0, mean), m);
    // K = W^H J W / (2i): Hermitian; its eigenvectors give a K-orthogonal basis.
    const MatrixXcd K = W.adjoint() * J.cast<Complex>() * W / Complex(0.0, 2.0);
    Eigen::SelfAdjointEigenSolver<MatrixXcd> krein(0.5 * (K + K.adjoint()));
    for (Index j = 0; j < m; ++j) {
      const double kappa = krein.eigenvalues()[j];
      if (!(std::abs(kappa) > 1e-14)) {
        reject("a centre eigenspace on which the symplectic form degenerates (K = " +
                   format_number(kappa) + ")",
               ev);
      }
      VectorXcd w = W * krein.eigenvectors().col(j) / std::sqrt(std::abs(kappa));
      if (m == 1) w = fix_phase(w, dof, neck);
      const int sign = kappa > 0.0 ? 1 : -1;
      nf.C.col(column) = w.real();
      nf.C.col(dof + column) = sign * w.imag();
      // The frequency of this column: the Rayleigh quotient of M on w.
      const Complex rayleigh = w.dot(M.cast<Complex>() * w) / w.squaredNorm();
      nf.omegas.push_back(m == 1 ? frequencies[members[0]] : rayleigh.imag());
      nf.krein_signs.push_back(sign);
      nf.clusters.push_back(c);
      ++column;
    }
  }

  nf.C_inverse = -J * nf.C.transpose() * J;  // C^-1 = J^-1 C^T J for a symplectic C
  nf.symplectic_error = (nf.C.transpose() * J * nf.C - J).cwiseAbs().maxCoeff();
  nf.Lambda = nf.C_inverse * M * nf.C;
  nf.Delta = nf.C_inverse * D * nf.C;
  nf.normal_form_error =
      (nf.Lambda - standard_normal_form_matrix(nf.lambda, nf.omegas, nf.krein_signs))
          .cwiseAbs()
          .maxCoeff();
  nf.eigenvalues_M = VectorXcd::Zero(n2);
  nf.eigenvalues_M[0] = nf.lambda;
  nf.eigenvalues_M[1] = -nf.lambda;
  for (int k = 0; k + 1 < dof; ++k) {
    nf.eigenvalues_M[2 + 2 * k] = Complex(0.0, nf.omegas[k]);
    nf.eigenvalues_M[3 + 2 * k] = Complex(0.0, -nf.omegas[k]);
  }

  nf.coupling = VectorXd::Zero(dof);
  const double largest = nf.Delta.cwiseAbs().maxCoeff();
  for (int k = 1; k < dof; ++k) {
    for (const int i : {0, dof}) {
      for (const int j : {k, dof + k}) {
        nf.coupling[k] =
            std::max({nf.coupling[k], std::abs(nf.Delta(i, j)), std::abs(nf.Delta(j, i))});
      }
    }
    if (largest > 0.0 && nf.coupling[k] > options.coupling_tolerance * largest) {
      nf.coupled_centers.push_back(k);
    }
  }
  nf.coupling_size = nf.coupling.maxCoeff();
  nf.coupled = !nf.coupled_centers.empty();
  set_damped_spectrum(M, D, options, &nf);
  nf.options = options;
  return nf;
}

}  // namespace escape
