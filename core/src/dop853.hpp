#pragma once
// Internal to flow_dop853.cpp: the explicit Runge-Kutta method DOP853 of Hairer, Norsett & Wanner
// (Dormand-Prince 8(5,3), 12 stages, 7th-order dense output), on Eigen vectors of fixed or
// dynamic size, without SUNDIALS. For the 4-dimensional systems of this library the
// N_Vector operations of SUNDIALS cost far more than the vector field (80 % of a neck
// classification, docs/nonlinear.md "Performance"); here a step is a few dozen inlined
// loops over 4 doubles. The step size control, the error norm and the initial step follow
// SciPy's DOP853 (scipy/integrate/_ivp/rk.py, common.py), so the steps match a
// straightforward SciPy code.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace escape::dop853 {

// Generated from SciPy 1.10 scipy/integrate/_ivp/dop853_coefficients.py (BSD-3), which
// transcribes Hairer's dop853.f: Dormand-Prince 8(5,3) with a 7th-order dense output.
inline constexpr int kStages = 12;          // stages of a step (the 13th is f(t + h, y_new))
inline constexpr int kExtendedStages = 16;  // with the three extra stages of the dense output
inline constexpr double kC[kExtendedStages] = {0.0,
                                               0.05260015195876773,
                                               0.0789002279381516,
                                               0.1183503419072274,
                                               0.2816496580927726,
                                               0.3333333333333333,
                                               0.25,
                                               0.3076923076923077,
                                               0.6512820512820513,
                                               0.6,
                                               0.8571428571428571,
                                               1.0,
                                               1.0,
                                               0.1,
                                               0.2,
                                               0.7777777777777778};
inline constexpr double kA[kExtendedStages][kExtendedStages] = {
    {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.05260015195876773, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
     0.0},
    {0.0197250569845379, 0.0591751709536137, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
     0.0, 0.0, 0.0},
    {0.02958758547680685, 0.0, 0.08876275643042054, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
     0.0, 0.0, 0.0, 0.0},
    {0.2413651341592667, 0.0, -0.8845494793282861, 0.924834003261792, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
     0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.037037037037037035, 0.0, 0.0, 0.17082860872947386, 0.12546768756682242, 0.0, 0.0, 0.0, 0.0,
     0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.037109375, 0.0, 0.0, 0.17025221101954405, 0.06021653898045596, -0.017578125, 0.0, 0.0, 0.0,
     0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.03709200011850479, 0.0, 0.0, 0.17038392571223998, 0.10726203044637328, -0.015319437748624402,
     0.008273789163814023, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.6241109587160757, 0.0, 0.0, -3.3608926294469414, -0.868219346841726, 27.59209969944671,
     20.154067550477894, -43.48988418106996, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.47766253643826434, 0.0, 0.0, -2.4881146199716677, -0.590290826836843, 21.230051448181193,
     15.279233632882423, -33.28821096898486, -0.020331201708508627, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
     0.0},
    {-0.9371424300859873, 0.0, 0.0, 5.186372428844064, 1.0914373489967295, -8.149787010746927,
     -18.52006565999696, 22.739487099350505, 2.4936055526796523, -3.0467644718982196, 0.0, 0.0, 0.0,
     0.0, 0.0, 0.0},
    {2.273310147516538, 0.0, 0.0, -10.53449546673725, -2.0008720582248625, -17.9589318631188,
     27.94888452941996, -2.8589982771350235, -8.87285693353063, 12.360567175794303,
     0.6433927460157636, 0.0, 0.0, 0.0, 0.0, 0.0},
    {0.054293734116568765, 0.0, 0.0, 0.0, 0.0, 4.450312892752409, 1.8915178993145003,
     -5.801203960010585, 0.3111643669578199, -0.1521609496625161, 0.20136540080403034,
     0.04471061572777259, 0.0, 0.0, 0.0, 0.0},
    {0.056167502283047954, 0.0, 0.0, 0.0, 0.0, 0.0, 0.25350021021662483, -0.2462390374708025,
     -0.12419142326381637, 0.15329179827876568, 0.00820105229563469, 0.007567897660545699,
     -0.008298, 0.0, 0.0, 0.0},
    {0.03183464816350214, 0.0, 0.0, 0.0, 0.0, 0.028300909672366776, 0.053541988307438566,
     -0.05492374857139099, 0.0, 0.0, -0.00010834732869724932, 0.0003825710908356584,
     -0.00034046500868740456, 0.1413124436746325, 0.0, 0.0},
    {-0.42889630158379194, 0.0, 0.0, 0.0, 0.0, -4.697621415361164, 7.683421196062599,
     4.06898981839711, 0.3567271874552811, 0.0, 0.0, 0.0, -0.0013990241651590145,
     2.9475147891527724, -9.15095847217987, 0.0},
};
inline constexpr double kB[kStages] = {0.054293734116568765,
                                       0.0,
                                       0.0,
                                       0.0,
                                       0.0,
                                       4.450312892752409,
                                       1.8915178993145003,
                                       -5.801203960010585,
                                       0.3111643669578199,
                                       -0.1521609496625161,
                                       0.20136540080403034,
                                       0.04471061572777259};
inline constexpr double kE3[kStages + 1] = {-0.18980075407240762,
                                            0.0,
                                            0.0,
                                            0.0,
                                            0.0,
                                            4.450312892752409,
                                            1.8915178993145003,
                                            -5.801203960010585,
                                            -0.4226823213237919,
                                            -0.1521609496625161,
                                            0.20136540080403034,
                                            0.02265179219836082,
                                            0.0};
inline constexpr double kE5[kStages + 1] = {0.01312004499419488,
                                            0.0,
                                            0.0,
                                            0.0,
                                            0.0,
                                            -1.2251564463762044,
                                            -0.4957589496572502,
                                            1.6643771824549864,
                                            -0.35032884874997366,
                                            0.3341791187130175,
                                            0.08192320648511571,
                                            -0.022355307863886294,
                                            0.0};
inline constexpr double kD[4][kExtendedStages] = {
    {-8.428938276109013, 0.0, 0.0, 0.0, 0.0, 0.5667149535193777, -3.0689499459498917,
     2.38466765651207, 2.117034582445028, -0.871391583777973, 2.2404374302607883,
     0.6315787787694688, -0.08899033645133331, 18.148505520854727, -9.194632392478356,
     -4.436036387594894},
    {10.427508642579134, 0.0, 0.0, 0.0, 0.0, 242.28349177525817, 165.20045171727028,
     -374.5467547226902, -22.113666853125306, 7.733432668472264, -30.674084731089398,
     -9.332130526430229, 15.697238121770845, -31.139403219565178, -9.35292435884448,
     35.81684148639408},
    {19.985053242002433, 0.0, 0.0, 0.0, 0.0, -387.0373087493518, -189.17813819516758,
     527.8081592054236, -11.57390253995963, 6.8812326946963, -1.0006050966910838,
     0.7777137798053443, -2.778205752353508, -60.19669523126412, 84.32040550667716,
     11.99229113618279},
    {-25.69393346270375, 0.0, 0.0, 0.0, 0.0, -154.18974869023643, -231.5293791760455,
     357.6391179106141, 93.40532418362432, -37.45832313645163, 104.0996495089623, 29.8402934266605,
     -43.53345659001114, 96.32455395918828, -39.17726167561544, -149.72683625798564},
};

inline constexpr double kSafety = 0.9;
inline constexpr double kMinFactor = 0.2;
inline constexpr double kMaxFactor = 10.0;
inline constexpr double kErrorExponent = -1.0 / 8.0;  // error estimator of order 7

enum class StepStatus { kAccepted, kRhsFailure, kStepTooSmall };

// One trajectory. `Rhs` is bool(double t, const Vec& y, Vec& f), false on failure.
// kDynamicOrderSums: the error norms sum their terms in the order of Eigen's dynamic-size
// reduction also for a fixed-size Vec (Eigen unrolls a fixed-size sum of 6 or more terms in
// another association), so that a fixed-size stepper takes the dynamic-size one's steps bit for
// bit. For 4 terms both orders agree.
template <class Vec, bool kDynamicOrderSums = false>
class Stepper {
 public:
  template <class Rhs>
  bool start(Rhs& rhs, double t0, const Vec& y0, double direction, double rtol, double atol,
             double max_step) {
    t_ = t0;
    y_ = y0;
    direction_ = direction;
    rtol_ = rtol;
    atol_ = atol;
    max_step_ = max_step > 0.0 ? max_step : std::numeric_limits<double>::infinity();
    for (auto& k : k_) k.resizeLike(y0);
    f_.resizeLike(y0);
    if constexpr (Vec::SizeAtCompileTime == Eigen::Dynamic) {
      for (Vec* v : {&scratch_.dy, &scratch_.stage_y, &scratch_.e3, &scratch_.scale}) {
        v->resizeLike(y0);
      }
    }
    if (!rhs(t_, y_, f_)) return false;
    ++evaluations_;
    // SciPy's select_initial_step (Hairer, Norsett & Wanner, sec. II.4).
    const Vec scale = (atol_ + y_.array().abs() * rtol_).matrix();
    const double d0 = rms(y_, scale), d1 = rms(f_, scale);
    const double h0 = d0 < 1e-5 || d1 < 1e-5 ? 1e-6 : 0.01 * d0 / d1;
    Vec y1 = y_ + h0 * direction_ * f_;
    Vec f1;
    f1.resizeLike(y0);
    if (!rhs(t_ + h0 * direction_, y1, f1)) return false;
    ++evaluations_;
    const double d2 = rms((f1 - f_).eval(), scale) / h0;
    const double h1 = d1 <= 1e-15 && d2 <= 1e-15 ? std::max(1e-6, h0 * 1e-3)
                                                 : std::pow(0.01 / std::max(d1, d2), 1.0 / 8.0);
    h_abs_ = std::min(100 * h0, h1);
    return true;
  }

  // One accepted step towards t_bound (never past it).
  template <class Rhs>
  StepStatus step(Rhs& rhs, double t_bound) {
    const double min_step =
        10.0 *
        std::abs(std::nextafter(t_, direction_ * std::numeric_limits<double>::infinity()) - t_);
    double h_abs = h_abs_ > max_step_ ? max_step_ : h_abs_ < min_step ? min_step : h_abs_;
    bool rejected = false;
    while (true) {
      if (h_abs < min_step) return StepStatus::kStepTooSmall;
      double t_new = t_ + h_abs * direction_;
      if (direction_ * (t_new - t_bound) > 0.0) t_new = t_bound;
      const double h = t_new - t_;
      h_abs = std::abs(h);
      if (!stages(rhs, h)) return StepStatus::kRhsFailure;
      const double error = error_norm(h);
      if (error < 1.0) {
        double factor = error == 0.0
                            ? kMaxFactor
                            : std::min(kMaxFactor, kSafety * std::pow(error, kErrorExponent));
        if (rejected) factor = std::min(1.0, factor);
        h_abs_ = h_abs * factor;
        h_ = h;
        t_old_ = t_;
        y_old_ = y_;
        t_ = t_new;
        y_ = y_new_;
        f_old_ = f_;
        f_ = k_[kStages];
        dense_ready_ = false;
        return StepStatus::kAccepted;
      }
      h_abs *= std::max(kMinFactor, kSafety * std::pow(error, kErrorExponent));
      rejected = true;
    }
  }

  // The dense output on the last step [t_old, t] (three more stages, once per step).
  template <class Rhs>
  bool prepare_dense(Rhs& rhs) {
    if (dense_ready_) return true;
    Scratch local;
    Vec &dy = scratch(local).dy, &stage_y = scratch(local).stage_y;
    for (int s = kStages + 1; s < kExtendedStages; ++s) {
      dy = kA[s][0] * k_[0];
      for (int j = 1; j < s; ++j) {
        if (kA[s][j] != 0.0) dy += kA[s][j] * k_[static_cast<std::size_t>(j)];
      }
      stage_y = y_old_ + h_ * dy;
      if (!rhs(t_old_ + kC[s] * h_, stage_y, k_[static_cast<std::size_t>(s)])) return false;
      ++evaluations_;
    }
    Vec& delta = dy;
    delta = y_ - y_old_;
    dense_[0] = delta;
    dense_[1] = h_ * f_old_ - delta;
    dense_[2] = 2.0 * delta - h_ * (f_ + f_old_);
    for (int i = 0; i < 4; ++i) {
      Vec& sum = stage_y;
      sum = kD[i][0] * k_[0];
      for (int j = 1; j < kExtendedStages; ++j) {
        if (kD[i][j] != 0.0) sum += kD[i][j] * k_[static_cast<std::size_t>(j)];
      }
      dense_[static_cast<std::size_t>(3 + i)] = h_ * sum;
    }
    dense_ready_ = true;
    return true;
  }

  // The interpolant at t in [t_old, t] (after prepare_dense).
  Vec dense(double t) const {
    const double x = (t - t_old_) / h_;
    Vec y = Vec::Zero(y_.size());
    for (int i = 0; i < 7; ++i) {
      y += dense_[static_cast<std::size_t>(6 - i)];
      y *= i % 2 == 0 ? x : 1.0 - x;
    }
    return y + y_old_;
  }

  double t() const { return t_; }
  double t_old() const { return t_old_; }
  const Vec& y() const { return y_; }
  long evaluations() const { return evaluations_; }

 private:
  template <class Terms>
  static double sum(const Terms& terms) {
    if constexpr (kDynamicOrderSums && Vec::SizeAtCompileTime != Eigen::Dynamic) {
      const Vec values = terms.matrix();
      return Eigen::Map<const Eigen::VectorXd>(values.data(), values.size()).sum();
    } else {
      return terms.sum();
    }
  }

  static double rms(const Vec& v, const Vec& scale) {
    return std::sqrt(sum((v.array() / scale.array()).square()) / static_cast<double>(v.size()));
  }

  template <class Rhs>
  bool stages(Rhs& rhs, double h) {
    Scratch local;
    Vec &dy = scratch(local).dy, &stage_y = scratch(local).stage_y;
    k_[0] = f_;
    for (int s = 1; s < kStages; ++s) {
      dy = kA[s][0] * k_[0];
      for (int j = 1; j < s; ++j) {
        if (kA[s][j] != 0.0) dy += kA[s][j] * k_[static_cast<std::size_t>(j)];
      }
      stage_y = y_ + h * dy;
      if (!rhs(t_ + kC[s] * h, stage_y, k_[static_cast<std::size_t>(s)])) return false;
      ++evaluations_;
    }
    Vec& sum = dy;
    sum = kB[0] * k_[0];
    for (int j = 1; j < kStages; ++j) {
      if (kB[j] != 0.0) sum += kB[j] * k_[static_cast<std::size_t>(j)];
    }
    y_new_ = y_ + h * sum;
    if (!rhs(t_ + h, y_new_, k_[kStages])) return false;
    ++evaluations_;
    return true;
  }

  // SciPy's DOP853 error norm: the 5th-order estimate, damped by the 3rd-order one.
  double error_norm(double h) {
    Scratch local;
    Vec& scale = scratch(local).scale;
    scale = (atol_ + y_.array().abs().max(y_new_.array().abs()) * rtol_).matrix();
    Vec &e5 = scratch(local).dy, &e3 = scratch(local).e3;
    e5 = kE5[0] * k_[0];
    e3 = kE3[0] * k_[0];
    for (int j = 1; j <= kStages; ++j) {
      if (kE5[j] != 0.0) e5 += kE5[j] * k_[static_cast<std::size_t>(j)];
      if (kE3[j] != 0.0) e3 += kE3[j] * k_[static_cast<std::size_t>(j)];
    }
    const double n5 = sum((e5.array() / scale.array()).square());
    const double n3 = sum((e3.array() / scale.array()).square());
    if (n5 == 0.0 && n3 == 0.0) return 0.0;
    return std::abs(h) * n5 / std::sqrt((n5 + 0.01 * n3) * static_cast<double>(y_.size()));
  }

  double t_ = 0.0, t_old_ = 0.0, h_ = 0.0, h_abs_ = 0.0, direction_ = 1.0;
  double rtol_ = 0.0, atol_ = 0.0, max_step_ = 0.0;
  Vec y_, y_old_, y_new_, f_, f_old_;
  // Scratch of the stages, the dense output and the error norm: the member for a dynamic-size
  // Vec (sized once, so that a step allocates nothing), a local for a fixed-size one (which
  // the compiler keeps in registers).
  struct Scratch {
    Vec dy, stage_y, e3, scale;
  };
  Scratch& scratch(Scratch& local) {
    if constexpr (Vec::SizeAtCompileTime == Eigen::Dynamic) {
      return scratch_;
    } else {
      return local;
    }
  }
  Scratch scratch_;
  std::array<Vec, kExtendedStages> k_;
  std::array<Vec, 7> dense_;
  bool dense_ready_ = false;
  long evaluations_ = 0;
};

}  // namespace escape::dop853
