#include "escape/manifolds/stable_manifold_parameterization.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "escape/core/format.hpp"
#include "fixed_size_forms.hpp"

namespace escape {
namespace {

// K is built from a tape of the fixed-size vector field, and evaluated on 4-vectors.
const char* const kParameterization = "StableManifoldParameterization";
const char* const kTapes = "K is built on the fixed-size system";

const TwoDofSystem& fixed_size(const DynamicalSystem& system) {
  return detail::fixed_size_system(system, kParameterization, kTapes);
}

using Complex = std::complex<double>;
using autodiff::TapeOp;

// Monomials s1^a s2^b s3^c in graded order: degree n starts at n(n+1)(n+2)/6, and within
// it (b, c) sits at m(m+1)/2 + c with m = b + c (the power of s1 is n - m).
constexpr int triangle(int m) {
  return m * (m + 1) / 2;
}
constexpr int degree_offset(int n) {
  return n * (n + 1) * (n + 2) / 6;
}
constexpr int degree_size(int n) {
  return triangle(n + 1);
}
constexpr int monomial_index(int a, int b, int c) {
  return degree_offset(a + b + c) + triangle(b + c) + c;
}

// out (degree ka + kb) += a (degree ka) * b (degree kb), homogeneous parts.
void multiply_add(const double* a, int ka, const double* b, int kb, double* out) {
  for (int m1 = 0; m1 <= ka; ++m1) {
    for (int c1 = 0; c1 <= m1; ++c1) {
      const double x = a[triangle(m1) + c1];
      if (x == 0.0) continue;
      for (int m2 = 0; m2 <= kb; ++m2) {
        double* o = out + triangle(m1 + m2) + c1;
        const double* bm = b + triangle(m2);
        for (int c2 = 0; c2 <= m2; ++c2) o[c2] += x * bm[c2];
      }
    }
  }
}

// The recorded vector field in truncated Taylor arithmetic, one degree at a time.
class TaylorTape {
 public:
  TaylorTape(const autodiff::VectorFieldTape& tape, int order)
      : tape_(tape), order_(order), size_(degree_offset(order + 1)) {
    series_.assign(tape.nodes.size(), std::vector<double>(static_cast<std::size_t>(size_), 0.0));
    companion_.resize(tape.nodes.size());
    for (std::size_t k = 0; k < tape.nodes.size(); ++k) {
      if (tape.nodes[k].op == TapeOp::kSin || tape.nodes[k].op == TapeOp::kCos) {
        companion_[k].assign(static_cast<std::size_t>(size_), 0.0);
      }
    }
    delta_.assign(tape.nodes.size(),
                  std::vector<double>(static_cast<std::size_t>(degree_size(order)), 0.0));
    touched_.assign(tape.nodes.size(), 0);
    scratch_.assign(static_cast<std::size_t>(degree_size(order)), 0.0);
  }

  // Degree n of every node, with the inputs' degree n from `inputs` (4 graded series).
  void evaluate(int n, const std::array<std::vector<double>, kStateDimension>& inputs) {
    const int off = degree_offset(n), len = degree_size(n);
    for (std::size_t k = 0; k < tape_.nodes.size(); ++k) {
      const autodiff::TapeNode& node = tape_.nodes[k];
      double* c = series_[k].data() + off;
      std::fill(c, c + len, 0.0);
      const double* a = node.a >= 0 && node.op != TapeOp::kInput ? part(node.a, n) : nullptr;
      const double* b = node.b >= 0 ? part(node.b, n) : nullptr;
      switch (node.op) {
        case TapeOp::kInput:
          std::copy_n(inputs[static_cast<std::size_t>(node.a)].data() + off, len, c);
          break;
        case TapeOp::kConstant:
          if (n == 0) c[0] = node.constant;
          break;
        case TapeOp::kAdd:
          for (int i = 0; i < len; ++i) c[i] = a[i] + b[i];
          break;
        case TapeOp::kSub:
          for (int i = 0; i < len; ++i) c[i] = a[i] - b[i];
          break;
        case TapeOp::kNeg:
          for (int i = 0; i < len; ++i) c[i] = -a[i];
          break;
        case TapeOp::kScale:
          for (int i = 0; i < len; ++i) c[i] = node.constant * a[i];
          break;
        case TapeOp::kShift:
          for (int i = 0; i < len; ++i) c[i] = a[i];
          if (n == 0) c[0] += node.constant;
          break;
        case TapeOp::kMul:
          for (int j = 0; j <= n; ++j)
            multiply_add(part(node.a, j), j, part(node.b, n - j), n - j, c);
          break;
        case TapeOp::kDiv: {
          // c = a / b: c_n = (a_n - sum_{j=1..n} b_j c_{n-j}) / b_0.
          const double b0 = part(node.b, 0)[0];
          std::copy_n(a, len, c);
          for (int i = 0; i < len; ++i) c[i] = -c[i];
          for (int j = 1; j <= n; ++j) multiply_add(part(node.b, j), j, part(k, n - j), n - j, c);
          for (int i = 0; i < len; ++i) c[i] = -c[i] / b0;
          break;
        }
        case TapeOp::kSqrt: {
          if (n == 0) {
            c[0] = std::sqrt(a[0]);
            break;
          }
          const double b0 = part(k, 0)[0];
          for (int j = 1; j < n; ++j) multiply_add(part(k, j), j, part(k, n - j), n - j, c);
          for (int i = 0; i < len; ++i) c[i] = (a[i] - c[i]) / (2.0 * b0);
          break;
        }
        case TapeOp::kExp: {
          if (n == 0) {
            c[0] = std::exp(a[0]);
            break;
          }
          // n b_n = sum_{j=1..n} j a_j b_{n-j}.
          for (int j = 1; j <= n; ++j) weighted(node.a, j, static_cast<double>(j) / n, k, n - j, c);
          break;
        }
        case TapeOp::kLog: {
          if (n == 0) {
            c[0] = std::log(a[0]);
            break;
          }
          // a_0 b_n = a_n - (1/n) sum_{j=1..n-1} j b_j a_{n-j}.
          for (int j = 1; j < n; ++j) weighted(k, j, static_cast<double>(j) / n, node.a, n - j, c);
          const double a0 = part(node.a, 0)[0];
          for (int i = 0; i < len; ++i) c[i] = (a[i] - c[i]) / a0;
          break;
        }
        case TapeOp::kSin:
        case TapeOp::kCos: {
          // s' = c a', c' = -s a' with ' the Euler operator.
          const bool is_sin = node.op == TapeOp::kSin;
          double* other = companion_[k].data() + off;
          std::fill(other, other + len, 0.0);
          double* s = is_sin ? c : other;
          double* co = is_sin ? other : c;
          if (n == 0) {
            s[0] = std::sin(a[0]);
            co[0] = std::cos(a[0]);
            break;
          }
          const std::vector<double>& sin_series = is_sin ? series_[k] : companion_[k];
          const std::vector<double>& cos_series = is_sin ? companion_[k] : series_[k];
          for (int j = 1; j <= n; ++j) {
            const double w = static_cast<double>(j) / n;
            const double* aj = part(node.a, j);
            std::fill(scratch_.begin(), scratch_.begin() + len, 0.0);
            multiply_add(aj, j, cos_series.data() + degree_offset(n - j), n - j, scratch_.data());
            for (int i = 0; i < len; ++i) s[i] += w * scratch_[static_cast<std::size_t>(i)];
            std::fill(scratch_.begin(), scratch_.begin() + len, 0.0);
            multiply_add(aj, j, sin_series.data() + degree_offset(n - j), n - j, scratch_.data());
            for (int i = 0; i < len; ++i) co[i] -= w * scratch_[static_cast<std::size_t>(i)];
          }
          break;
        }
        case TapeOp::kAntiderivative: {
          if (n == 0) {
            c[0] = node.function(a[0]);
            break;
          }
          // As kLog with the denominator b: b_0 c_n = a_n - (1/n) sum_{j=1..n-1} j c_j b_{n-j}.
          for (int j = 1; j < n; ++j) weighted(k, j, static_cast<double>(j) / n, node.b, n - j, c);
          const double b0 = part(node.b, 0)[0];
          for (int i = 0; i < len; ++i) c[i] = (a[i] - c[i]) / b0;
          break;
        }
        case TapeOp::kPow: {
          const double p = node.constant;
          if (n == 0) {
            c[0] = std::pow(a[0], p);
            break;
          }
          // n a_0 b_n = sum_{j=1..n} (p j - (n - j)) a_j b_{n-j}.
          const double a0 = part(node.a, 0)[0];
          for (int j = 1; j <= n; ++j) {
            weighted(node.a, j, (p * j - (n - j)) / (n * a0), k, n - j, c);
          }
          break;
        }
      }
    }
  }

  // Adds to degree n of every node what the inputs' degree-n parts `inputs` add: the
  // degree-n part is affine in them, with the degree-0 values as coefficients.
  void add_linear(int n, const std::array<std::vector<double>, kStateDimension>& inputs) {
    const int off = degree_offset(n), len = degree_size(n);
    for (std::size_t k = 0; k < tape_.nodes.size(); ++k) {
      const autodiff::TapeNode& node = tape_.nodes[k];
      double* d = delta_[k].data();
      touched_[k] = 0;
      const bool ta =
          node.op != TapeOp::kInput && node.a >= 0 && touched_[static_cast<std::size_t>(node.a)];
      const bool tb = node.b >= 0 && touched_[static_cast<std::size_t>(node.b)];
      const double* da = ta ? delta_[static_cast<std::size_t>(node.a)].data() : nullptr;
      const double* db = tb ? delta_[static_cast<std::size_t>(node.b)].data() : nullptr;
      auto value = [&](int index) { return series_[static_cast<std::size_t>(index)][0]; };
      auto set_scaled = [&](const double* x, double w) {
        for (int i = 0; i < len; ++i) d[i] = w * x[i];
      };
      switch (node.op) {
        case TapeOp::kInput:
          std::copy_n(inputs[static_cast<std::size_t>(node.a)].data() + off, len, d);
          touched_[k] = 1;
          break;
        case TapeOp::kConstant:
          break;
        case TapeOp::kAdd:
        case TapeOp::kSub: {
          if (!ta && !tb) break;
          const double sign = node.op == TapeOp::kAdd ? 1.0 : -1.0;
          for (int i = 0; i < len; ++i) d[i] = (ta ? da[i] : 0.0) + sign * (tb ? db[i] : 0.0);
          touched_[k] = 1;
          break;
        }
        case TapeOp::kMul: {
          if (!ta && !tb) break;
          const double a0 = value(node.a), b0 = value(node.b);
          for (int i = 0; i < len; ++i) d[i] = (ta ? b0 * da[i] : 0.0) + (tb ? a0 * db[i] : 0.0);
          touched_[k] = 1;
          break;
        }
        case TapeOp::kDiv: {
          if (!ta && !tb) break;
          const double b0 = value(node.b), c0 = series_[k][0];
          for (int i = 0; i < len; ++i) d[i] = ((ta ? da[i] : 0.0) - (tb ? c0 * db[i] : 0.0)) / b0;
          touched_[k] = 1;
          break;
        }
        default: {
          if (!ta) break;
          const double a0 = value(node.a), c0 = series_[k][0];
          double w = 1.0;
          switch (node.op) {
            case TapeOp::kNeg:
              w = -1.0;
              break;
            case TapeOp::kScale:
              w = node.constant;
              break;
            case TapeOp::kShift:
              w = 1.0;
              break;
            case TapeOp::kSqrt:
              w = 0.5 / c0;
              break;
            case TapeOp::kExp:
              w = c0;
              break;
            case TapeOp::kLog:
              w = 1.0 / a0;
              break;
            case TapeOp::kSin:
              w = companion_[k][0];  // cos
              break;
            case TapeOp::kCos:
              w = -companion_[k][0];  // -sin
              break;
            case TapeOp::kPow:
              w = node.constant * c0 / a0;
              break;
            case TapeOp::kAntiderivative:
              w = 1.0 / value(node.b);
              break;
            default:
              break;
          }
          set_scaled(da, w);
          touched_[k] = 1;
          if (node.op == TapeOp::kSin || node.op == TapeOp::kCos) {
            const double wc = node.op == TapeOp::kSin ? -c0 : c0;  // d cos = -sin, d sin = cos
            double* other = companion_[k].data() + off;
            for (int i = 0; i < len; ++i) other[i] += wc * da[i];
          }
          break;
        }
      }
      if (touched_[k]) {
        double* c = series_[k].data() + off;
        for (int i = 0; i < len; ++i) c[i] += d[i];
      }
    }
  }

  // Degree n of output i.
  void output(int i, int n, double* out) const {
    const autodiff::TapeTerm& t = tape_.outputs[static_cast<std::size_t>(i)];
    const int len = degree_size(n);
    if (t.node < 0) {
      std::fill(out, out + len, 0.0);
      if (n == 0) out[0] = t.constant;
      return;
    }
    std::copy_n(part(t.node, n), len, out);
  }

 private:
  const double* part(int node, int n) const {
    return series_[static_cast<std::size_t>(node)].data() + degree_offset(n);
  }
  // out += w * x_j * y_{n-j} (nodes x, y).
  void weighted(int x, int j, double w, int y, int m, double* out) {
    const int len = degree_size(j + m);
    std::fill(scratch_.begin(), scratch_.begin() + len, 0.0);
    multiply_add(part(x, j), j, part(y, m), m, scratch_.data());
    for (int i = 0; i < len; ++i) out[i] += w * scratch_[static_cast<std::size_t>(i)];
  }

  const autodiff::VectorFieldTape& tape_;
  int order_;
  int size_;
  std::vector<std::vector<double>> series_;
  std::vector<std::vector<double>> companion_;  // cos of a sin node, sin of a cos node
  std::vector<std::vector<double>> delta_;
  std::vector<char> touched_;
  std::vector<double> scratch_;
};

// Homogeneous polynomials of degree m in (s2, s3), indexed by the power of s3, written in
// sigma2 = s2 - i s3, sigma3 = s2 + i s3 (indexed by the power of sigma3), and back.
struct FocusConversion {
  std::vector<Eigen::MatrixXcd> to_sigma, to_s;

  FocusConversion(int order, bool focus) {
    for (int m = 0; m <= order; ++m) {
      if (!focus) {
        to_sigma.push_back(Eigen::MatrixXcd::Identity(m + 1, m + 1));
        to_s.push_back(Eigen::MatrixXcd::Identity(m + 1, m + 1));
        continue;
      }
      const Complex i(0.0, 1.0);
      // s2 = (sigma2 + sigma3) / 2, s3 = i (sigma2 - sigma3) / 2.
      to_sigma.push_back(expand(m, {0.5, 0.5}, {0.5 * i, -0.5 * i}));
      // sigma2 = s2 - i s3, sigma3 = s2 + i s3.
      to_s.push_back(expand(m, {1.0, -i}, {1.0, i}));
    }
  }

  // Column j: x^(m-j) y^j with x, y linear forms (coefficients of the first and second
  // variable), expanded in the powers of the second variable.
  static Eigen::MatrixXcd expand(int m, std::array<Complex, 2> x, std::array<Complex, 2> y) {
    Eigen::MatrixXcd out = Eigen::MatrixXcd::Zero(m + 1, m + 1);
    for (int j = 0; j <= m; ++j) {
      std::vector<Complex> p{1.0};
      auto times = [&p](const std::array<Complex, 2>& f) {
        std::vector<Complex> q(p.size() + 1, 0.0);
        for (std::size_t k = 0; k < p.size(); ++k) {
          q[k] += p[k] * f[0];
          q[k + 1] += p[k] * f[1];
        }
        p = std::move(q);
      };
      for (int k = 0; k < m - j; ++k) times(x);
      for (int k = 0; k < j; ++k) times(y);
      for (int k = 0; k <= m; ++k) out(k, j) = p[static_cast<std::size_t>(k)];
    }
    return out;
  }
};

// Directions on the unit sphere (Fibonacci lattice).
std::vector<Eigen::Vector3d> sphere_directions(int count) {
  std::vector<Eigen::Vector3d> out;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < count; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / count;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    out.emplace_back(r * std::cos(golden * k), r * std::sin(golden * k), z);
  }
  return out;
}

}  // namespace

bool ParameterizationOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (order < 1 || order > 60) return fail("order must be 1..60, got " + format_number(order));
  if (!(resonance_tolerance >= 0.0) || !(resonance_tolerance < 1.0)) {
    return fail("resonance_tolerance must be in [0, 1), got " + format_number(resonance_tolerance));
  }
  if (!(trust_distance > 0.0)) {
    return fail("trust_distance must be > 0, got " + format_number(trust_distance));
  }
  if (!(max_radius > 0.0) || !std::isfinite(max_radius)) {
    return fail("max_radius must be > 0, got " + format_number(max_radius));
  }
  return true;
}

std::vector<std::array<int, 3>> StableManifoldParameterization::monomial_exponents(int degree) {
  std::vector<std::array<int, 3>> out;
  for (int m = 0; m <= degree; ++m) {
    for (int c = 0; c <= m; ++c) out.push_back({degree - m, m - c, c});
  }
  return out;
}

StableManifoldParameterization::StableManifoldParameterization(
    const DynamicalSystem& general_system, const Saddle& general_saddle, double energy,
    const ParameterizationOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const TwoDofSystem& system = fixed_size(general_system);
  const TwoDofSaddle saddle = detail::fixed_size_saddle(general_saddle, kParameterization, kTapes);
  std::string error;
  if (!options.IsValid(&error)) {
    throw std::invalid_argument("StableManifoldParameterization: " + error);
  }
  const TwoDofDampedSpectrum& damped = saddle.normal_form.damped;
  if (damped.type != DampedSaddleType::kSaddleFocus &&
      damped.type != DampedSaddleType::kOverdamped) {
    throw std::invalid_argument("StableManifoldParameterization needs a damped saddle (" +
                                damped.description + ")");
  }
  if (!(energy > 0.0) || !std::isfinite(energy)) {
    throw std::invalid_argument("StableManifoldParameterization: the energy must be > 0, got " +
                                format_number(energy));
  }
  order_ = options.order;
  equilibrium_ = saddle.state();
  a_ = saddle.linearization.A;
  beta1_ = damped.beta1;
  unstable_left_ = damped.unstable_left;
  focus_ = damped.type == DampedSaddleType::kSaddleFocus;

  // The stable eigenvectors and their eigenvalues (Rayleigh quotients, checked).
  unstable_ = damped.basis.col(0);
  const State& u1 = unstable_;
  Eigen::Matrix<double, kStateDimension, 3> b;
  b << damped.basis.col(1), damped.basis.col(2), damped.basis.col(3);
  std::array<Complex, 3> lambda;
  auto rayleigh = [&](const Eigen::Vector4cd& v) {
    return Complex(v.dot(a_.cast<Complex>() * v) / v.squaredNorm());
  };
  auto check = [&](const Eigen::Vector4cd& v, Complex mu) {
    const double r = (a_.cast<Complex>() * v - mu * v).norm() / (a_.norm() * v.norm());
    if (!(r < 1e-8)) {
      throw std::logic_error(
          "StableManifoldParameterization: the normal form's stable basis is "
          "not an eigenbasis (residual " +
          format_number(r) + ")");
    }
  };
  lambda[0] = rayleigh(b.col(0).cast<Complex>());
  check(b.col(0).cast<Complex>(), lambda[0]);
  if (focus_) {
    const Eigen::Vector4cd v =
        b.col(1).cast<Complex>() + Complex(0.0, 1.0) * b.col(2).cast<Complex>();
    const Complex mu = rayleigh(v);
    check(v, mu);
    lambda[1] = mu;
    lambda[2] = std::conj(mu);
    lambda_ << lambda[0].real(), 0, 0, 0, mu.real(), mu.imag(), 0, -mu.imag(), mu.real();
  } else {
    for (int j = 1; j < 3; ++j) {
      lambda[static_cast<std::size_t>(j)] = rayleigh(b.col(j).cast<Complex>());
      check(b.col(j).cast<Complex>(), lambda[static_cast<std::size_t>(j)]);
    }
    lambda_ = Eigen::Vector3d(lambda[0].real(), lambda[1].real(), lambda[2].real()).asDiagonal();
  }
  eigenvalues_ = {Complex(beta1_), lambda[0], lambda[1], lambda[2]};

  // Scaled so that L(h) = {s^T M s / 2 = h} lies in |s_j| <= 1 (a common scale for the
  // focus pair, which keeps its rotation a rotation).
  const Eigen::Matrix3d m = b.transpose() * saddle.linearization.hessian * b;
  Eigen::LLT<Eigen::Matrix3d> llt(m);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument(
        "StableManifoldParameterization: H2 is not positive on the stable subspace");
  }
  const Eigen::Matrix3d m_inverse = llt.solve(Eigen::Matrix3d::Identity());
  std::array<double, 3> scale;
  for (int j = 0; j < 3; ++j)
    scale[static_cast<std::size_t>(j)] = std::sqrt(2.0 * energy * m_inverse(j, j));
  if (focus_) scale[1] = scale[2] = std::max(scale[1], scale[2]);
  for (int j = 0; j < 3; ++j) linear_.col(j) = scale[static_cast<std::size_t>(j)] * b.col(j);
  summary_.scales = scale;
  summary_.focus = focus_;
  summary_.order = order_;
  const Matrix4 drop_unstable = Matrix4::Identity() - u1 * unstable_left_.transpose();
  from_linear_ = (linear_.transpose() * linear_).inverse() * linear_.transpose() * drop_unstable;

  build(system, options);
  build_tables();
  if (options.sample_spheres) sample_error(system, options);
  summary_.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void StableManifoldParameterization::build(const TwoDofSystem& system,
                                           const ParameterizationOptions& options) {
  const std::optional<autodiff::VectorFieldTape> tape = system.vector_field_tape(equilibrium_);
  if (!tape) {
    throw std::invalid_argument(
        "StableManifoldParameterization: the system's vector field cannot be recorded as a tape "
        "(its model's templates do not accept the recording scalars)");
  }
  summary_.tape_nodes = static_cast<int>(tape->nodes.size());
  const int n_max = order_;
  const std::size_t size = static_cast<std::size_t>(degree_offset(n_max + 1));
  for (auto& k : k_) k.assign(size, 0.0);
  for (auto& r : r_) r.assign(size, 0.0);
  // Degree 1: K_1 = B, R_1 = Lambda.
  for (int i = 0; i < kStateDimension; ++i) {
    for (int j = 0; j < 3; ++j) {
      const std::array<int, 3> e{j == 0, j == 1, j == 2};
      k_[static_cast<std::size_t>(i)][static_cast<std::size_t>(monomial_index(e[0], e[1], e[2]))] =
          linear_(i, j);
    }
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      r_[static_cast<std::size_t>(i)]
        [static_cast<std::size_t>(monomial_index(j == 0, j == 1, j == 2))] = lambda_(i, j);
    }
  }
  std::array<std::vector<double>, kStateDimension> inputs = k_;
  for (int i = 0; i < kStateDimension; ++i)
    inputs[static_cast<std::size_t>(i)][0] = equilibrium_[i];

  TaylorTape taylor(*tape, n_max);
  taylor.evaluate(0, inputs);
  taylor.evaluate(1, inputs);
  {
    // The tape's degree 1 is A B: invariance at first order, f_1 = B Lambda.
    Eigen::Matrix<double, kStateDimension, 3> f1;
    std::vector<double> out(3);
    for (int i = 0; i < kStateDimension; ++i) {
      taylor.output(i, 1, out.data());
      // Degree 1, (b, c) index: s1 at 0, s2 at 1, s3 at 2.
      f1(i, 0) = out[0];
      f1(i, 1) = out[1];
      f1(i, 2) = out[2];
    }
    summary_.linear_defect = (f1 - linear_ * lambda_).norm() / (a_ * linear_).norm();
  }

  // Eigen-coordinates of A: P = [u1, B W], W: s -> sigma, and c_j the factor of R-hat_j in
  // P^-1 B W (1/2 for the focus pair: K_1 = u2 s1 + (v sigma2 + conj(v) sigma3) / 2).
  Eigen::Matrix4cd p;
  p.col(0) = unstable_.cast<Complex>();
  std::array<double, 3> factor{1.0, 1.0, 1.0};
  if (focus_) {
    const Eigen::Vector4cd v =
        linear_.col(1).cast<Complex>() + Complex(0.0, 1.0) * linear_.col(2).cast<Complex>();
    p.col(1) = linear_.col(0).cast<Complex>();
    p.col(2) = v;
    p.col(3) = v.conjugate();
    factor = {1.0, 0.5, 0.5};
  } else {
    for (int j = 0; j < 3; ++j) p.col(j + 1) = linear_.col(j).cast<Complex>();
  }
  const Eigen::Matrix4cd p_inverse = p.inverse();
  const FocusConversion conversion(n_max, focus_);

  std::array<std::vector<double>, kStateDimension> rhs;
  std::array<std::vector<double>, kStateDimension> degree_n;
  for (auto& v : rhs) v.assign(static_cast<std::size_t>(degree_size(n_max)), 0.0);
  std::vector<double> derivative(static_cast<std::size_t>(degree_size(n_max)), 0.0);
  for (auto& v : degree_n) v.assign(size, 0.0);
  summary_.degree_norms.assign(static_cast<std::size_t>(n_max + 1), 0.0);
  summary_.degree_norms[1] = linear_.cwiseAbs().sum();

  for (int n = 2; n <= n_max; ++n) {
    const int len = degree_size(n), off = degree_offset(n);
    // N_n: the tape at degree n with K_n = 0 (inputs' degree n are zero so far).
    taylor.evaluate(n, inputs);
    for (int i = 0; i < kStateDimension; ++i) {
      taylor.output(i, n, rhs[static_cast<std::size_t>(i)].data());
      for (int q = 0; q < len; ++q)
        rhs[static_cast<std::size_t>(i)][static_cast<std::size_t>(q)] *= -1.0;
    }
    // + sum_{k=2..n-1} DK_(n+1-k) R_k (resonant terms of R only).
    if (!r_linear_) {
      for (int k = 2; k < n; ++k) {
        const int mdeg = n + 1 - k;  // degree of K_m
        for (int j = 0; j < 3; ++j) {
          const double* rk = r_[static_cast<std::size_t>(j)].data() + degree_offset(k);
          bool any = false;
          for (int q = 0; q < degree_size(k); ++q) any = any || rk[q] != 0.0;
          if (!any) continue;
          for (int i = 0; i < kStateDimension; ++i) {
            // d K_m^i / d s_j, degree m - 1.
            std::fill(derivative.begin(), derivative.end(), 0.0);
            for (const auto& e : monomial_exponents(mdeg)) {
              if (e[static_cast<std::size_t>(j)] == 0) continue;
              std::array<int, 3> d = e;
              --d[static_cast<std::size_t>(j)];
              derivative[static_cast<std::size_t>(triangle(d[1] + d[2]) + d[2])] +=
                  e[static_cast<std::size_t>(j)] *
                  k_[static_cast<std::size_t>(i)]
                    [static_cast<std::size_t>(monomial_index(e[0], e[1], e[2]))];
            }
            multiply_add(derivative.data(), mdeg - 1, rk, k,
                         rhs[static_cast<std::size_t>(i)].data());
          }
        }
      }
    }
    // Solve block by block (power a of s1, m = n - a of the focus pair).
    for (auto& v : degree_n) std::fill(v.begin() + off, v.begin() + off + len, 0.0);
    std::array<std::vector<double>, 3> r_n;
    for (auto& v : r_n) v.assign(static_cast<std::size_t>(len), 0.0);
    for (int mm = 0; mm <= n; ++mm) {
      const int a = n - mm;
      const Eigen::MatrixXcd& to_sigma = conversion.to_sigma[static_cast<std::size_t>(mm)];
      const Eigen::MatrixXcd& to_s = conversion.to_s[static_cast<std::size_t>(mm)];
      Eigen::MatrixXcd block(kStateDimension, mm + 1);  // rhs in sigma monomials
      for (int i = 0; i < kStateDimension; ++i) {
        Eigen::VectorXcd c(mm + 1);
        for (int q = 0; q <= mm; ++q)
          c[q] = rhs[static_cast<std::size_t>(i)][static_cast<std::size_t>(triangle(mm) + q)];
        block.row(i) = (to_sigma * c).transpose();
      }
      const Eigen::MatrixXcd eigen_rhs = p_inverse * block;
      Eigen::MatrixXcd k_sigma = Eigen::MatrixXcd::Zero(kStateDimension, mm + 1);
      Eigen::MatrixXcd r_sigma = Eigen::MatrixXcd::Zero(3, mm + 1);
      for (int q = 0; q <= mm; ++q) {
        // sigma monomial sigma1^a sigma2^(mm-q) sigma3^q.
        const Complex alpha_lambda = static_cast<double>(a) * eigenvalues_[1] +
                                     static_cast<double>(mm - q) * eigenvalues_[2] +
                                     static_cast<double>(q) * eigenvalues_[3];
        for (int j = 0; j < kStateDimension; ++j) {
          const Complex divisor = eigenvalues_[static_cast<std::size_t>(j)] - alpha_lambda;
          const Complex value = eigen_rhs(j, q);
          const bool resonant =
              j > 0 && std::abs(divisor) < options.resonance_tolerance *
                                               std::abs(eigenvalues_[static_cast<std::size_t>(j)]);
          if (resonant) {
            r_sigma(j - 1, q) = -value / factor[static_cast<std::size_t>(j - 1)];
            if (std::abs(value) > 0.0) r_linear_ = false;
            ParameterizationResonance res;
            res.degree = n;
            res.exponents = {a, mm - q, q};
            res.direction = j - 1;
            res.divisor = std::abs(divisor) / std::abs(eigenvalues_[static_cast<std::size_t>(j)]);
            summary_.resonances.push_back(res);
          } else {
            k_sigma(j, q) = value / divisor;
          }
        }
      }
      // Back to real coordinates: K = P k in s monomials; R = W R-hat in s monomials.
      const Eigen::MatrixXcd k_state = p * k_sigma;
      Eigen::MatrixXcd r_state(3, mm + 1);
      if (focus_) {
        const Complex i(0.0, 1.0);
        r_state.row(0) = r_sigma.row(0);
        r_state.row(1) = 0.5 * (r_sigma.row(1) + r_sigma.row(2));
        r_state.row(2) = 0.5 * i * (r_sigma.row(1) - r_sigma.row(2));
      } else {
        r_state = r_sigma;
      }
      for (int i = 0; i < kStateDimension; ++i) {
        const Eigen::VectorXcd c = to_s * k_state.row(i).transpose();
        for (int q = 0; q <= mm; ++q) {
          degree_n[static_cast<std::size_t>(i)][static_cast<std::size_t>(off + triangle(mm) + q)] =
              c[q].real();
        }
      }
      for (int i = 0; i < 3; ++i) {
        const Eigen::VectorXcd c = to_s * r_state.row(i).transpose();
        for (int q = 0; q <= mm; ++q)
          r_n[static_cast<std::size_t>(i)][static_cast<std::size_t>(triangle(mm) + q)] =
              c[q].real();
      }
    }
    double norm = 0.0;
    for (int i = 0; i < kStateDimension; ++i) {
      for (int q = 0; q < len; ++q) {
        const double v = degree_n[static_cast<std::size_t>(i)][static_cast<std::size_t>(off + q)];
        k_[static_cast<std::size_t>(i)][static_cast<std::size_t>(off + q)] = v;
        inputs[static_cast<std::size_t>(i)][static_cast<std::size_t>(off + q)] = v;
        norm += std::abs(v);
      }
    }
    for (int i = 0; i < 3; ++i) {
      std::copy_n(r_n[static_cast<std::size_t>(i)].data(), len,
                  r_[static_cast<std::size_t>(i)].data() + off);
    }
    summary_.degree_norms[static_cast<std::size_t>(n)] = norm;
    // The nodes' degree n with K_n in place (the degree-n parts are affine in it).
    if (n < n_max) taylor.add_linear(n, degree_n);
  }
}

void StableManifoldParameterization::fill_monomials(const Eigen::Vector3d& s, int degree,
                                                    Eigen::VectorXd& mono) const {
  // s1^a s2^b s3^c from degree n - 1: times s1 where a > 0, else times s2 (b > 0), else s3.
  mono.resize(degree_offset(degree + 1));
  mono[0] = 1.0;
  for (int n = 1; n <= degree; ++n) {
    const int off = degree_offset(n), prev = degree_offset(n - 1);
    const int below = degree_size(n - 1);
    for (int q = 0; q < below; ++q) mono[off + q] = mono[prev + q] * s[0];
    const int last = off + triangle(n), prev_last = prev + triangle(n - 1);
    for (int c = 0; c < n; ++c) mono[last + c] = mono[prev_last + c] * s[1];
    mono[last + n] = mono[prev_last + n - 1] * s[2];
  }
}

void StableManifoldParameterization::build_tables() {
  // Row i: K_i; row 4 + 4 j + i: d K_i / d s_j (monomials of degree <= N - 1); R in r_table_.
  const int size = degree_offset(order_ + 1);
  table_.setZero(kTableRows, size);
  r_table_.setZero(3, size);
  for (int n = 1; n <= order_; ++n) {
    for (const auto& e : monomial_exponents(n)) {
      const int q = monomial_index(e[0], e[1], e[2]);
      for (int i = 0; i < kStateDimension; ++i) {
        const double k = k_[static_cast<std::size_t>(i)][static_cast<std::size_t>(q)];
        table_(i, q) = k;
        for (int j = 0; j < 3; ++j) {
          if (e[static_cast<std::size_t>(j)] == 0) continue;
          std::array<int, 3> d = e;
          --d[static_cast<std::size_t>(j)];
          table_(kStateDimension + kStateDimension * j + i, monomial_index(d[0], d[1], d[2])) +=
              e[static_cast<std::size_t>(j)] * k;
        }
      }
      for (int j = 0; j < 3; ++j) {
        r_table_(j, q) = r_[static_cast<std::size_t>(j)][static_cast<std::size_t>(q)];
      }
    }
  }
}

State StableManifoldParameterization::point(const Eigen::Vector3d& s) const {
  return point(s, nullptr, order_);
}

State StableManifoldParameterization::point(
    const Eigen::Vector3d& s, Eigen::Matrix<double, kStateDimension, 3>* jacobian) const {
  return point(s, jacobian, order_);
}

State StableManifoldParameterization::point(const Eigen::Vector3d& s,
                                            Eigen::Matrix<double, kStateDimension, 3>* jacobian,
                                            int degree) const {
  degree = std::clamp(degree, 1, order_);
  thread_local Eigen::VectorXd mono;
  fill_monomials(s, degree, mono);
  const int columns = degree_offset(degree + 1);
  if (jacobian == nullptr) {
    return equilibrium_ + table_.topLeftCorner(kStateDimension, columns) * mono;
  }
  const Eigen::Matrix<double, kTableRows, 1> v = table_.leftCols(columns) * mono;
  for (int j = 0; j < 3; ++j) {
    jacobian->col(j) = v.segment<kStateDimension>(kStateDimension + kStateDimension * j);
  }
  return equilibrium_ + v.head<kStateDimension>();
}

double StableManifoldParameterization::component(const Eigen::Vector3d& s, int i,
                                                 int degree) const {
  degree = std::clamp(degree, 1, order_);
  thread_local Eigen::VectorXd mono;
  fill_monomials(s, degree, mono);
  return equilibrium_[i] + table_.row(i).head(degree_offset(degree + 1)).dot(mono);
}

Eigen::Vector3d StableManifoldParameterization::dynamics(const Eigen::Vector3d& s) const {
  if (r_linear_) return lambda_ * s;
  thread_local Eigen::VectorXd mono;
  fill_monomials(s, order_, mono);
  return r_table_ * mono;
}

Eigen::Vector3d StableManifoldParameterization::flow(const Eigen::Vector3d& s, double t) const {
  if (r_linear_) return linear_flow(t) * s;
  // Lawson RK4: classical RK4 on u = exp(-Lambda t) s, u' = exp(-Lambda t) N(exp(Lambda t) u)
  // with N = R - Lambda the resonant terms, which are small beside Lambda s, so the steps'
  // error is that of N only. Steps of a tenth of the fastest rate's time scale.
  const double fastest = std::abs(eigenvalues_[1]) + std::abs(eigenvalues_[2]);
  const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(t) * fastest * 10.0)));
  const double dt = t / steps;
  const Eigen::Matrix3d half = linear_flow(0.5 * dt), half_back = linear_flow(-0.5 * dt);
  const Eigen::Matrix3d full = linear_flow(dt), full_back = linear_flow(-dt);
  auto nonlinear = [this](const Eigen::Vector3d& x) {
    return Eigen::Vector3d(dynamics(x) - lambda_ * x);
  };
  Eigen::Vector3d x = s;
  for (int k = 0; k < steps; ++k) {
    // In the frame of the step's start: u(0) = x; exp(Lambda dt/2) maps to the midpoint.
    const Eigen::Vector3d k1 = nonlinear(x);
    const Eigen::Vector3d k2 = half_back * nonlinear(half * (x + 0.5 * dt * k1));
    const Eigen::Vector3d k3 = half_back * nonlinear(half * (x + 0.5 * dt * k2));
    const Eigen::Vector3d k4 = full_back * nonlinear(full * (x + dt * k3));
    x = full * (x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4));
  }
  return x;
}

Eigen::Matrix3d StableManifoldParameterization::linear_flow(double t) const {
  // exp(Lambda t), Lambda = [-beta2] (+) [[-delta, w], [-w, -delta]] (or diagonal).
  Eigen::Matrix3d e = Eigen::Matrix3d::Zero();
  e(0, 0) = std::exp(lambda_(0, 0) * t);
  if (focus_) {
    const double decay = std::exp(lambda_(1, 1) * t), w = lambda_(1, 2) * t;
    e(1, 1) = e(2, 2) = decay * std::cos(w);
    e(1, 2) = decay * std::sin(w);
    e(2, 1) = -decay * std::sin(w);
  } else {
    e(1, 1) = std::exp(lambda_(1, 1) * t);
    e(2, 2) = std::exp(lambda_(2, 2) * t);
  }
  return e;
}

State StableManifoldParameterization::defect(const DynamicalSystem& system,
                                             const Eigen::Vector3d& s) const {
  return defect_on(fixed_size(system), s);
}

State StableManifoldParameterization::defect_on(const TwoDofSystem& system,
                                                const Eigen::Vector3d& s) const {
  Eigen::Matrix<double, kStateDimension, 3> dk;
  const State k = point(s, &dk);
  return system.vector_field(k) - dk * dynamics(s);
}

double StableManifoldParameterization::error_bound(const DynamicalSystem& general,
                                                   double radius) const {
  const TwoDofSystem& system = fixed_size(general);
  static const std::vector<Eigen::Vector3d> directions = sphere_directions(24);
  double worst = 0.0;
  for (const Eigen::Vector3d& d : directions) {
    const State e = defect_on(system, radius * d);
    worst = std::max(worst, std::abs(unstable_left_.dot(e)));
  }
  return worst * unstable_.norm() / beta1_;
}

double StableManifoldParameterization::cylinder_error_bound(const DynamicalSystem& general,
                                                            double fast_radius,
                                                            double focus_radius) const {
  const TwoDofSystem& system = fixed_size(general);
  // Under the linear part of R, |s1| and |(s2, s3)| both decrease: the forward orbit of a
  // point of the cylinder stays in it. Sampled on its rims at 4 heights and 4 radii.
  // The rims |s1| = a with |(s2, s3)| = b (where the majorant of the defect, sum |c_alpha|
  // |s1|^a1 |s_focus|^(a2 + a3), peaks), and with either radius 0.
  constexpr int kAngles = 12;
  double worst = 0.0;
  const std::array<std::pair<double, double>, 3> rims = {std::pair{fast_radius, focus_radius},
                                                         std::pair{fast_radius, 0.0},
                                                         std::pair{0.0, focus_radius}};
  for (const auto& [height, radius] : rims) {
    for (int sign = -1; sign <= 1; sign += 2) {
      const int angles = radius > 0.0 ? kAngles : 1;
      for (int k = 0; k < angles; ++k) {
        const double phi = 2.0 * std::numbers::pi * (k + 0.5 * (sign > 0)) / kAngles;
        const Eigen::Vector3d s(sign * height, radius * std::cos(phi), radius * std::sin(phi));
        worst = std::max(worst, std::abs(unstable_left_.dot(defect_on(system, s))));
      }
    }
  }
  return worst * unstable_.norm() / beta1_;
}

void StableManifoldParameterization::sample_error(const TwoDofSystem& system,
                                                  const ParameterizationOptions& options) {
  // Radii from 1/4 of L(h) outwards by factors of 1.25; the envelope (the ball, not the
  // sphere) is what bounds the distance.
  double envelope = 0.0;
  summary_.trusted_radius = 0.0;
  bool trusted = true;
  for (double r = 0.25; r <= options.max_radius * (1.0 + 1e-12) && trusted; r *= 1.25) {
    envelope = std::max(envelope, error_bound(system, r));
    summary_.radii.push_back(r);
    summary_.errors.push_back(envelope);
    if (trusted && envelope <= options.trust_distance) {
      summary_.trusted_radius = r;
    } else if (trusted) {
      trusted = false;
      // Between the last trusted radius and this one the error grows like a power:
      // interpolate log-linearly.
      const std::size_t k = summary_.radii.size() - 1;
      if (k > 0 && summary_.errors[k - 1] > 0.0) {
        const double r0 = summary_.radii[k - 1], e0 = summary_.errors[k - 1];
        const double slope = std::log(envelope / e0) / std::log(r / r0);
        if (slope > 0.0) {
          summary_.trusted_radius = r0 * std::pow(options.trust_distance / e0, 1.0 / slope);
        }
      }
    }
  }
}

std::vector<State> StableManifoldParameterization::coefficients(int degree) const {
  if (degree < 0 || degree > order_) {
    throw std::invalid_argument("StableManifoldParameterization::coefficients: degree must be 0.." +
                                format_number(order_) + ", got " + format_number(degree));
  }
  std::vector<State> out;
  for (const auto& e : monomial_exponents(degree)) {
    State c;
    for (int i = 0; i < kStateDimension; ++i) {
      c[i] = k_[static_cast<std::size_t>(i)]
               [static_cast<std::size_t>(monomial_index(e[0], e[1], e[2]))];
    }
    out.push_back(c);
  }
  return out;
}

Eigen::Vector3d StableManifoldParameterization::linear_coordinates(const State& dz) const {
  return from_linear_ * dz;
}

}  // namespace escape
