#include "escape/core/flow.hpp"

#include <arkode/arkode_erkstep.h>
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "dop853.hpp"

namespace escape {
namespace {

struct NVectorDeleter {
  void operator()(_generic_N_Vector* v) const { N_VDestroy(v); }
};
using NVectorPtr = std::unique_ptr<_generic_N_Vector, NVectorDeleter>;

struct MatrixDeleter {
  void operator()(_generic_SUNMatrix* m) const { SUNMatDestroy(m); }
};
struct LinearSolverDeleter {
  void operator()(_generic_SUNLinearSolver* s) const { SUNLinSolFree(s); }
};
struct NonlinearSolverDeleter {
  void operator()(_generic_SUNNonlinearSolver* s) const { SUNNonlinSolFree(s); }
};

Eigen::Map<State> as_state(double* v) {
  return Eigen::Map<State>(v);
}
Eigen::Map<State> as_state(N_Vector v) {
  return as_state(N_VGetArrayPointer(v));
}

// What the C callbacks see.
struct CallbackData {
  const DynamicalSystem* system = nullptr;
  const std::vector<FlowEvent>* events = nullptr;
  int tangents = 0;  // variational columns integrated after the state
  std::string error;
};

using TangentMap = Eigen::Map<Eigen::Matrix<double, 4, Eigen::Dynamic>>;

std::string describe(double t, const State& z) {
  std::ostringstream out;
  out.precision(17);
  out << "t = " << t << ", z = (" << z[0] << ", " << z[1] << ", " << z[2] << ", " << z[3] << ")";
  return out.str();
}

// SUNDIALS reports through an error handler; keep its messages for FlowResult::message
// instead of letting them reach stderr.
void error_handler(int error_code, const char* module, const char* function, char* message,
                   void* user_data) {
  auto* data = static_cast<CallbackData*>(user_data);
  if (error_code < 0 && data->error.empty()) {
    data->error = std::string(module) + "/" + function + ": " + message;
  }
}

// The right-hand side for y = (z, V) with `tangents` columns V after the state: f(z) and the
// variational equations V' = (df/dz) V. False, with the reason in *error, when the vector
// field or its Jacobian is not finite or the model throws.
bool evaluate_rhs(const DynamicalSystem& system, int tangents, double t, const double* y,
                  double* ydot, std::string* error) {
  const State z = Eigen::Map<const State>(y);
  auto not_finite = [&] {
    *error = "the vector field is not finite at " + describe(t, z) +
             " (a singularity of the model, e.g. a collision)";
    return false;
  };
  try {
    if (tangents == 0) {
      const State f = system.vector_field(z);
      if (!z.allFinite() || !f.allFinite()) return not_finite();
      as_state(ydot) = f;
      return true;
    }
    const FieldAndJacobian fj = system.vector_field_with_jacobian(z);
    if (!z.allFinite() || !fj.f.allFinite()) return not_finite();
    if (!fj.jacobian.allFinite()) {
      *error = "the Jacobian is not finite at " + describe(t, z);
      return false;
    }
    as_state(ydot) = fj.f;
    for (int c = 0; c < tangents; ++c) {
      const double* v = y + 4 * (1 + c);
      as_state(ydot + 4 * (1 + c)) = fj.jacobian.col(0) * v[0] + fj.jacobian.col(1) * v[1] +
                                     fj.jacobian.col(2) * v[2] + fj.jacobian.col(3) * v[3];
    }
    return true;
  } catch (const std::exception& e) {
    *error = std::string("the model threw at ") + describe(t, z) + ": " + e.what();
    return false;
  }
}

int rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* data = static_cast<CallbackData*>(user_data);
  return evaluate_rhs(*data->system, data->tangents, t, N_VGetArrayPointer(y),
                      N_VGetArrayPointer(ydot), &data->error)
             ? 0
             : -1;
}

int root_callback(sunrealtype t, N_Vector y, sunrealtype* gout, void* user_data) {
  auto* data = static_cast<CallbackData*>(user_data);
  const State z = as_state(y);
  try {
    for (std::size_t i = 0; i < data->events->size(); ++i) {
      gout[i] = (*data->events)[i].function(t, z);
      if (!std::isfinite(gout[i])) {
        data->error = "event '" + (*data->events)[i].name + "' is not finite at " + describe(t, z);
        return -1;
      }
    }
    return 0;
  } catch (const std::exception& e) {
    data->error = std::string("an event function threw at ") + describe(t, z) + ": " + e.what();
    return -1;
  }
}

int jacobian_callback(sunrealtype, N_Vector y, N_Vector, SUNMatrix jac, void* user_data, N_Vector,
                      N_Vector, N_Vector) {
  auto* data = static_cast<CallbackData*>(user_data);
  try {
    const Matrix4 m = data->system->vector_field_jacobian(as_state(y));
    if (!m.allFinite()) return -1;
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) SM_ELEMENT_D(jac, i, j) = m(i, j);
    }
    return 0;
  } catch (const std::exception& e) {
    data->error = std::string("the Jacobian threw: ") + e.what();
    return -1;
  }
}

std::vector<int> root_directions(const std::vector<FlowEvent>& events) {
  std::vector<int> dirs;
  for (const auto& e : events) {
    dirs.push_back(e.direction == EventDirection::kIncreasing   ? 1
                   : e.direction == EventDirection::kDecreasing ? -1
                                                                : 0);
  }
  return dirs;
}

enum class SolveStatus { kSuccess, kRoot, kTooMuchWork, kCallbackFailure, kFailure };

// The SUNDIALS calls the driver needs. ARKODE's ERKStep and CVODES have the same
// signatures and return codes for all of them except creation and re-initialization, so
// one integrator class serves both through this table.
struct PackageApi {
  int (*reinit)(void* mem, double t0, N_Vector y0);
  int (*tolerances)(void*, sunrealtype, sunrealtype);
  int (*user_data)(void*, void*);
  int (*error_handler)(void*, ARKErrHandlerFn, void*);
  int (*max_hnil_warns)(void*, int);
  int (*max_step)(void*, sunrealtype);
  int (*root_init)(void*, int, ARKRootFn);
  int (*root_direction)(void*, int*);
  int (*no_inactive_root_warn)(void*);
  int (*root_info)(void*, int*);
  int (*max_num_steps)(void*, long);
  int (*num_steps)(void*, long*);
  int (*num_rhs_evals)(void*, long*);
  int (*evolve)(void*, sunrealtype, N_Vector, sunrealtype*, int);
  char* (*flag_name)(long);
  void (*free)(void**);
};

static_assert(ARK_SUCCESS == CV_SUCCESS && ARK_TSTOP_RETURN == CV_TSTOP_RETURN &&
              ARK_ROOT_RETURN == CV_ROOT_RETURN && ARK_TOO_MUCH_WORK == CV_TOO_MUCH_WORK &&
              ARK_RHSFUNC_FAIL == CV_RHSFUNC_FAIL &&
              ARK_FIRST_RHSFUNC_ERR == CV_FIRST_RHSFUNC_ERR &&
              ARK_UNREC_RHSFUNC_ERR == CV_UNREC_RHSFUNC_ERR && ARK_RTFUNC_FAIL == CV_RTFUNC_FAIL &&
              ARK_NORMAL == CV_NORMAL);

const PackageApi kErkApi{
    [](void* mem, double t0, N_Vector y0) { return ERKStepReInit(mem, rhs_callback, t0, y0); },
    ERKStepSStolerances,
    ERKStepSetUserData,
    ERKStepSetErrHandlerFn,
    ERKStepSetMaxHnilWarns,
    ERKStepSetMaxStep,
    ERKStepRootInit,
    ERKStepSetRootDirection,
    ERKStepSetNoInactiveRootWarn,
    ERKStepGetRootInfo,
    ERKStepSetMaxNumSteps,
    ERKStepGetNumSteps,
    ERKStepGetNumRhsEvals,
    ERKStepEvolve,
    ERKStepGetReturnFlagName,
    ERKStepFree,
};

const PackageApi kCvodesApi{
    [](void* mem, double t0, N_Vector y0) { return CVodeReInit(mem, t0, y0); },
    CVodeSStolerances,
    CVodeSetUserData,
    CVodeSetErrHandlerFn,
    CVodeSetMaxHnilWarns,
    CVodeSetMaxStep,
    CVodeRootInit,
    CVodeSetRootDirection,
    CVodeSetNoInactiveRootWarn,
    CVodeGetRootInfo,
    CVodeSetMaxNumSteps,
    CVodeGetNumSteps,
    CVodeGetNumRhsEvals,
    CVode,
    CVodeGetReturnFlagName,
    CVodeFree,
};

void check(int flag, const char* what) {
  if (flag < 0) {
    throw std::runtime_error(std::string(what) + " failed with flag " + std::to_string(flag));
  }
}

bool is_erk(FlowMethod method) {
  return method != FlowMethod::kAdams && method != FlowMethod::kBdf;
}

ARKODE_ERKTableID erk_table(FlowMethod method) {
  return method == FlowMethod::kFehlberg8 ? ARKODE_FEHLBERG_13_7_8
         : method == FlowMethod::kVerner6 ? ARKODE_VERNER_8_5_6
                                          : ARKODE_DORMAND_PRINCE_7_4_5;
}

// One SUNDIALS integrator (memory, state vector and solvers) for states of `length`
// components. Creating one costs dozens of allocations, so integrate() keeps them per
// thread and re-initializes them for each trajectory (ERKStepReInit / CVodeReInit);
// everything a call sets is set again by the next one.
class Integrator {
 public:
  Integrator(FlowMethod method, int length, SUNContext ctx)
      : method_(method), length_(length), api_(is_erk(method) ? &kErkApi : &kCvodesApi) {
    y_.reset(N_VNew_Serial(length, ctx));
    if (!y_) throw std::runtime_error("N_VNew_Serial failed");
    N_VConst(0.0, y_.get());
    if (is_erk(method)) {
      mem_ = ERKStepCreate(rhs_callback, 0.0, y_.get(), ctx);
      if (mem_ == nullptr) throw std::runtime_error("ERKStepCreate failed");
      // Once: ERKStep sizes its stage vectors at the first step and does not resize them
      // for a table with more stages set later.
      check(ERKStepSetTableNum(mem_, erk_table(method)), "ERKStepSetTableNum");
    } else {
      const bool bdf = method == FlowMethod::kBdf;
      mem_ = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx);
      if (mem_ == nullptr) throw std::runtime_error("CVodeCreate failed");
      check(CVodeInit(mem_, rhs_callback, 0.0, y_.get()), "CVodeInit");
      if (bdf) {
        matrix_.reset(SUNDenseMatrix(length, length, ctx));
        linear_solver_.reset(SUNLinSol_Dense(y_.get(), matrix_.get(), ctx));
        check(CVodeSetLinearSolver(mem_, linear_solver_.get(), matrix_.get()),
              "CVodeSetLinearSolver");
        check(CVodeSetJacFn(mem_, jacobian_callback), "CVodeSetJacFn");
      } else {
        nonlinear_solver_.reset(SUNNonlinSol_FixedPoint(y_.get(), 0, ctx));
        check(CVodeSetNonlinearSolver(mem_, nonlinear_solver_.get()), "CVodeSetNonlinearSolver");
      }
    }
    check(api_->max_hnil_warns(mem_, -1), "SetMaxHnilWarns");
  }
  ~Integrator() {
    api_->free(&mem_);  // before the solvers and the vector it uses
  }
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  FlowMethod method() const { return method_; }
  int length() const { return length_; }
  N_Vector y() { return y_.get(); }

  // Starts a trajectory from the current content of y() at t0.
  void start(const FlowOptions& options, double t0, CallbackData* data) {
    check(api_->reinit(mem_, t0, y_.get()), "ReInit");
    check(api_->tolerances(mem_, options.relative_tolerance, options.absolute_tolerance),
          "SStolerances");
    check(api_->user_data(mem_, data), "SetUserData");
    check(api_->error_handler(mem_, error_handler, data), "SetErrHandlerFn");
    check(api_->max_step(mem_, options.max_step_size), "SetMaxStep");  // 0: no limit
    const int events = static_cast<int>(data->events->size());
    check(api_->root_init(mem_, events, events > 0 ? root_callback : nullptr), "RootInit");
    if (events > 0) {
      std::vector<int> dirs = root_directions(*data->events);
      check(api_->root_direction(mem_, dirs.data()), "SetRootDirection");
      check(api_->no_inactive_root_warn(mem_), "SetNoInactiveRootWarn");
    }
  }

  SolveStatus solve(double target, double* t_reached, std::string* flag) {
    const int result = api_->evolve(mem_, target, y_.get(), t_reached, CV_NORMAL);
    if (result == CV_SUCCESS || result == CV_TSTOP_RETURN) return SolveStatus::kSuccess;
    if (result == CV_ROOT_RETURN) return SolveStatus::kRoot;
    *flag = api_->flag_name(result);
    if (result == CV_TOO_MUCH_WORK) return SolveStatus::kTooMuchWork;
    if (result == CV_RHSFUNC_FAIL || result == CV_UNREC_RHSFUNC_ERR ||
        result == CV_FIRST_RHSFUNC_ERR || result == CV_RTFUNC_FAIL) {
      return SolveStatus::kCallbackFailure;
    }
    return SolveStatus::kFailure;
  }
  std::vector<int> root_info(int count) {
    std::vector<int> info(static_cast<std::size_t>(count), 0);
    api_->root_info(mem_, info.data());
    return info;
  }
  void set_max_steps(long steps) { api_->max_num_steps(mem_, steps); }
  long steps() {
    long n = 0;
    api_->num_steps(mem_, &n);
    return n;
  }
  long rhs_evaluations() {
    long n = 0;
    api_->num_rhs_evals(mem_, &n);
    return n;
  }

 private:
  FlowMethod method_;
  int length_;
  const PackageApi* api_;
  NVectorPtr y_;
  std::unique_ptr<_generic_SUNMatrix, MatrixDeleter> matrix_;
  std::unique_ptr<_generic_SUNLinearSolver, LinearSolverDeleter> linear_solver_;
  std::unique_ptr<_generic_SUNNonlinearSolver, NonlinearSolverDeleter> nonlinear_solver_;
  void* mem_ = nullptr;
};

// Per thread: the SUNDIALS context (contexts must not be shared between threads, and one
// per trajectory would cost more than a short integration) and the idle integrators.
// One struct, so that the integrators are freed before their context.
struct ThreadIntegrators {
  SUNContext ctx = nullptr;
  std::vector<std::unique_ptr<Integrator>> idle;

  ThreadIntegrators() {
    if (SUNContext_Create(nullptr, &ctx) != 0) throw std::runtime_error("SUNContext_Create failed");
  }
  ~ThreadIntegrators() {
    idle.clear();
    SUNContext_Free(&ctx);
  }
};

ThreadIntegrators& thread_integrators() {
  thread_local ThreadIntegrators state;
  return state;
}

// An integrator for one call: taken from this thread's idle ones (or made) and given back
// at the end, so that nested or concurrent calls on one thread never share one.
class IntegratorLease {
 public:
  // ERKStep integrators are not reused: after ERKStepReInit the trajectory is the same but
  // ARKODE may spend a few more right-hand sides than a fresh one (seen after a terminal
  // root return), so reuse would not be exactly "the results of a fresh integrator".
  IntegratorLease(FlowMethod method, int length, bool reuse) : reuse_(reuse && !is_erk(method)) {
    ThreadIntegrators& pool = thread_integrators();
    if (reuse_) {
      for (auto it = pool.idle.begin(); it != pool.idle.end(); ++it) {
        if ((*it)->method() == method && (*it)->length() == length) {
          integrator_ = std::move(*it);
          pool.idle.erase(it);
          return;
        }
      }
    }
    integrator_ = std::make_unique<Integrator>(method, length, pool.ctx);
  }
  ~IntegratorLease() {
    constexpr std::size_t kMaxIdle = 8;
    ThreadIntegrators& pool = thread_integrators();
    if (reuse_ && pool.idle.size() < kMaxIdle) pool.idle.push_back(std::move(integrator_));
  }
  IntegratorLease(const IntegratorLease&) = delete;
  IntegratorLease& operator=(const IntegratorLease&) = delete;

  Integrator* operator->() { return integrator_.get(); }

 private:
  bool reuse_;
  std::unique_ptr<Integrator> integrator_;
};

}  // namespace

std::string to_string(FlowMethod method) {
  switch (method) {
    case FlowMethod::kFehlberg8:
      return "arkode-fehlberg8";
    case FlowMethod::kVerner6:
      return "arkode-verner6";
    case FlowMethod::kDormandPrince5:
      return "arkode-dormand-prince5";
    case FlowMethod::kAdams:
      return "cvodes-adams";
    case FlowMethod::kBdf:
      return "cvodes-bdf";
    case FlowMethod::kDop853:
      return "dop853";
  }
  return "unknown";
}

std::string to_string(FlowStop stop) {
  switch (stop) {
    case FlowStop::kReachedEnd:
      return "reached end";
    case FlowStop::kTerminalEvent:
      return "terminal event";
    case FlowStop::kMaxSteps:
      return "max steps";
    case FlowStop::kNonFiniteState:
      return "non-finite state";
    case FlowStop::kIntegratorFailure:
      return "integrator failure";
  }
  return "unknown";
}

bool FlowOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error != nullptr) *error = why;
    return false;
  };
  if (!(relative_tolerance > 0.0) || !(absolute_tolerance > 0.0)) {
    return fail("tolerances must be > 0 (relative " + std::to_string(relative_tolerance) +
                ", absolute " + std::to_string(absolute_tolerance) + ")");
  }
  if (max_steps < 1) return fail("max_steps must be >= 1, got " + std::to_string(max_steps));
  if (!(max_step_size >= 0.0)) return fail("max_step_size must be >= 0");
  return true;
}

namespace {

// kDop853: the same contract as the SUNDIALS driver below (stop reasons, events with
// direction and terminal flag, dense output, messages), on the native DOP853 stepper.
// Events are found from the sign of each event function at the ends of every step and
// located on the step's 7th-order interpolant by Illinois-modified regula falsi; the time
// reported is the end of the final bracket on which the event function has changed sign.
template <class Vec>
FlowResult run_dop853(const DynamicalSystem& system, const Vec& y0, int tangents, double t_start,
                      double t_end, const std::vector<FlowEvent>& events,
                      const FlowOptions& options, const std::vector<double>& outputs,
                      std::vector<TangentMatrix>* tangents_at_events,
                      TangentMatrix* tangents_final) {
  std::string error;
  auto rhs = [&](double t, const Vec& y, Vec& f) -> bool {
    return evaluate_rhs(system, tangents, t, y.data(), f.data(), &error);
  };
  // Event values; false (with `error`) when one is not finite or throws.
  auto event_value = [&](std::size_t i, double t, const Vec& y, double* g) -> bool {
    const State z = y.template head<4>();
    try {
      *g = events[i].function(t, z);
    } catch (const std::exception& e) {
      error = std::string("an event function threw at ") + describe(t, z) + ": " + e.what();
      return false;
    }
    if (!std::isfinite(*g)) {
      error = "event '" + events[i].name + "' is not finite at " + describe(t, z);
      return false;
    }
    return true;
  };
  auto tangents_of = [&](const Vec& y) {
    return TangentMatrix(TangentMap(const_cast<double*>(y.data()) + 4, 4, tangents));
  };

  FlowResult result;
  const double direction = t_end > t_start ? 1.0 : -1.0;
  dop853::Stepper<Vec> stepper;
  auto fail = [&](FlowStop stop, const std::string& message, double t, const Vec& y) {
    result.stop = stop;
    result.message = message;
    result.t_final = t;
    result.z_final = y.template head<4>();
    result.rhs_evaluations = stepper.evaluations();
    if (tangents_final != nullptr) *tangents_final = tangents_of(y);
    return result;
  };
  if (!stepper.start(rhs, t_start, y0, direction, options.relative_tolerance,
                     options.absolute_tolerance, options.max_step_size)) {
    return fail(FlowStop::kNonFiniteState, error, t_start, y0);
  }
  std::vector<double> g_old(events.size());
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (!event_value(i, t_start, y0, &g_old[i])) {
      return fail(FlowStop::kNonFiniteState, error, t_start, y0);
    }
  }
  std::size_t next_output = 0;
  while (next_output < outputs.size() && outputs[next_output] == t_start) {
    result.samples.push_back({t_start, y0.template head<4>()});
    ++next_output;
  }

  struct Crossing {
    double t;
    std::size_t index;
  };
  std::vector<double> g_new(events.size());
  std::vector<Crossing> crossings;
  while (true) {
    if (result.steps >= options.max_steps) {
      return fail(FlowStop::kMaxSteps,
                  "max_steps = " + std::to_string(options.max_steps) + " reached at " +
                      describe(stepper.t(), stepper.y().template head<4>()),
                  stepper.t(), stepper.y());
    }
    const dop853::StepStatus status = stepper.step(rhs, t_end);
    if (status == dop853::StepStatus::kRhsFailure) {
      return fail(FlowStop::kNonFiniteState, error, stepper.t(), stepper.y());
    }
    if (status == dop853::StepStatus::kStepTooSmall) {
      return fail(FlowStop::kIntegratorFailure,
                  "dop853: the step size became too small at " +
                      describe(stepper.t(), stepper.y().template head<4>()),
                  stepper.t(), stepper.y());
    }
    ++result.steps;
    const double t_old = stepper.t_old(), t_new = stepper.t();
    bool dense_ready = false;
    auto dense = [&](double t) -> std::optional<Vec> {
      if (!dense_ready && !stepper.prepare_dense(rhs)) return std::nullopt;
      dense_ready = true;
      return stepper.dense(t);
    };

    crossings.clear();
    for (std::size_t i = 0; i < events.size(); ++i) {
      if (!event_value(i, t_new, stepper.y(), &g_new[i])) {
        return fail(FlowStop::kNonFiniteState, error, t_new, stepper.y());
      }
      const double a = g_old[i], b = g_new[i];
      const bool up = a < 0.0 && b >= 0.0, down = a > 0.0 && b <= 0.0;
      const EventDirection d = events[i].direction;
      if (!((up && d != EventDirection::kDecreasing) ||
            (down && d != EventDirection::kIncreasing))) {
        continue;
      }
      // Illinois on the interpolant: [lo, hi] with g(lo) of the old sign, g(hi) of the new.
      double lo = t_old, hi = t_new, g_lo = a, g_hi = b;
      int side = 0;
      const double resolution =
          4.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(t_old), std::abs(t_new));
      for (int iteration = 0; iteration < 100 && std::abs(hi - lo) > resolution && g_hi != 0.0;
           ++iteration) {
        double t = hi - g_hi * (hi - lo) / (g_hi - g_lo);
        if (!(direction * (t - lo) > 0.0 && direction * (hi - t) > 0.0)) t = 0.5 * (lo + hi);
        const std::optional<Vec> y = dense(t);
        double g = 0.0;
        if (!y) return fail(FlowStop::kNonFiniteState, error, t_old, stepper.y());
        if (!event_value(i, t, *y, &g)) return fail(FlowStop::kNonFiniteState, error, t, *y);
        if ((g < 0.0) == (a < 0.0) && g != 0.0) {
          lo = t;
          g_lo = g;
          if (side == -1) g_hi *= 0.5;
          side = -1;
        } else {
          hi = t;
          g_hi = g;
          if (side == 1) g_lo *= 0.5;
          side = 1;
        }
      }
      crossings.push_back({hi, i});
    }
    std::sort(crossings.begin(), crossings.end(), [&](const Crossing& x, const Crossing& y) {
      return direction * x.t < direction * y.t;
    });
    // Events up to and including the first terminal one; outputs up to where it stops.
    std::size_t recorded = crossings.size();
    bool terminal = false;
    for (std::size_t k = 0; k < crossings.size(); ++k) {
      if (events[crossings[k].index].terminal) {
        recorded = k + 1;
        terminal = true;
        break;
      }
    }
    const double t_stop = terminal ? crossings[recorded - 1].t : t_new;
    while (next_output < outputs.size() && direction * (outputs[next_output] - t_stop) <= 0.0) {
      const double t = outputs[next_output++];
      const std::optional<Vec> y = t == t_new ? std::optional<Vec>(stepper.y()) : dense(t);
      if (!y) return fail(FlowStop::kNonFiniteState, error, t_old, stepper.y());
      result.samples.push_back({t, y->template head<4>()});
    }
    for (std::size_t k = 0; k < recorded; ++k) {
      const Crossing& c = crossings[k];
      const std::optional<Vec> y = c.t == t_new ? std::optional<Vec>(stepper.y()) : dense(c.t);
      if (!y) return fail(FlowStop::kNonFiniteState, error, t_old, stepper.y());
      result.events.push_back(
          {static_cast<int>(c.index), events[c.index].name, c.t, y->template head<4>()});
      if (tangents_at_events != nullptr) tangents_at_events->push_back(tangents_of(*y));
      if (k + 1 == recorded && terminal) {
        result.stop = FlowStop::kTerminalEvent;
        result.message =
            "terminal event '" + events[c.index].name + "' at t = " + std::to_string(c.t);
        result.t_final = c.t;
        result.z_final = y->template head<4>();
        result.rhs_evaluations = stepper.evaluations();
        if (tangents_final != nullptr) *tangents_final = tangents_of(*y);
        return result;
      }
    }
    g_old = g_new;
    if (t_new == t_end) {
      result.stop = FlowStop::kReachedEnd;
      result.message = "reached t_end = " + std::to_string(t_end);
      result.t_final = t_new;
      result.z_final = stepper.y().template head<4>();
      result.rhs_evaluations = stepper.evaluations();
      if (tangents_final != nullptr) *tangents_final = tangents_of(stepper.y());
      return result;
    }
  }
}

// The driver shared by integrate() and integrate_variational(): y = (z, V) with V the
// tangent columns (none for a plain flow).
FlowResult run_flow(const DynamicalSystem& system, const State& z0, const TangentMatrix& v0,
                    double t_start, double t_end, const std::vector<FlowEvent>& events,
                    const FlowOptions& options, std::vector<TangentMatrix>* tangents_at_events,
                    TangentMatrix* tangents_final) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("integrate: " + error);
  if (!z0.allFinite()) throw std::invalid_argument("integrate: the initial state is not finite");
  if (!std::isfinite(t_start) || !std::isfinite(t_end) || t_start == t_end) {
    throw std::invalid_argument("integrate: need finite t_start != t_end, got " +
                                std::to_string(t_start) + ", " + std::to_string(t_end));
  }
  for (const auto& e : events) {
    if (!e.function)
      throw std::invalid_argument("integrate: event '" + e.name + "' has no function");
  }
  const double direction = t_end > t_start ? 1.0 : -1.0;
  std::vector<double> targets;
  for (double t : options.output_times) {
    if (!std::isfinite(t) || direction * (t - t_start) < 0.0 || direction * (t - t_end) > 0.0) {
      throw std::invalid_argument("integrate: output time " + std::to_string(t) +
                                  " is outside [t_start, t_end]");
    }
    targets.push_back(t);
  }
  std::sort(targets.begin(), targets.end(),
            [&](double a, double b) { return direction * a < direction * b; });
  const std::size_t output_count = targets.size();
  targets.push_back(t_end);

  CallbackData data;
  data.system = &system;
  data.events = &events;
  data.tangents = static_cast<int>(v0.cols());
  if (data.tangents > 0 && options.method == FlowMethod::kBdf) {
    throw std::invalid_argument(
        "integrate_variational: use an explicit or the Adams method, not BDF");
  }
  if (!v0.allFinite()) throw std::invalid_argument("integrate_variational: tangents not finite");
  if (options.method == FlowMethod::kDop853) {
    const std::vector<double> outputs(targets.begin(),
                                      targets.begin() + static_cast<long>(output_count));
    if (data.tangents == 0) {
      return run_dop853<State>(system, z0, 0, t_start, t_end, events, options, outputs, nullptr,
                               tangents_final);
    }
    // y = (z, V) on the stack for up to 4 columns (a full state transition matrix), so that
    // a step allocates nothing; a dynamic vector beyond (or when asked, to check that both
    // give the same results).
    auto run = [&]<class Vec>(Vec y0) {
      y0.template head<4>() = z0;
      TangentMap(y0.data() + 4, 4, data.tangents) = v0;
      return run_dop853<Vec>(system, y0, data.tangents, t_start, t_end, events, options, outputs,
                             tangents_at_events, tangents_final);
    };
    if (options.fixed_size_tangents) {
      switch (data.tangents) {
        case 1:
          return run(Eigen::Matrix<double, 8, 1>());
        case 2:
          return run(Eigen::Matrix<double, 12, 1>());
        case 3:
          return run(Eigen::Matrix<double, 16, 1>());
        case 4:
          return run(Eigen::Matrix<double, 20, 1>());
        default:
          break;
      }
    }
    return run(Eigen::VectorXd(4 * (1 + data.tangents)));
  }
  IntegratorLease stepper(options.method, 4 * (1 + data.tangents), options.reuse_integrator);
  N_Vector y = stepper->y();
  as_state(y) = z0;
  auto tangents = [&] { return TangentMap(N_VGetArrayPointer(y) + 4, 4, data.tangents); };
  if (data.tangents > 0) tangents() = v0;
  stepper->start(options, t_start, &data);

  FlowResult result;
  double t = t_start;
  bool finished = false;
  for (std::size_t k = 0; k < targets.size() && !finished; ++k) {
    const double target = targets[k];
    while (true) {
      const long remaining = options.max_steps - stepper->steps();
      if (remaining <= 0) {
        result.stop = FlowStop::kMaxSteps;
        result.message = "max_steps = " + std::to_string(options.max_steps) + " reached at " +
                         describe(t, as_state(y));
        finished = true;
        break;
      }
      stepper->set_max_steps(remaining);
      std::string flag;
      const SolveStatus status = stepper->solve(target, &t, &flag);
      if (status == SolveStatus::kSuccess) {
        if (k < output_count) result.samples.push_back({t, as_state(y)});
        break;
      }
      if (status == SolveStatus::kRoot) {
        bool terminal = false;
        const std::vector<int> info = stepper->root_info(static_cast<int>(events.size()));
        for (std::size_t i = 0; i < events.size(); ++i) {
          if (info[i] == 0) continue;
          result.events.push_back({static_cast<int>(i), events[i].name, t, as_state(y)});
          if (tangents_at_events != nullptr) tangents_at_events->push_back(tangents());
          terminal = terminal || events[i].terminal;
        }
        if (terminal) {
          result.stop = FlowStop::kTerminalEvent;
          result.message =
              "terminal event '" + result.events.back().name + "' at t = " + std::to_string(t);
          finished = true;
          break;
        }
        continue;
      }
      finished = true;
      if (status == SolveStatus::kTooMuchWork) {
        result.stop = FlowStop::kMaxSteps;
        result.message =
            "max_steps = " + std::to_string(options.max_steps) + " reached (" + flag + ")";
      } else if (status == SolveStatus::kCallbackFailure) {
        result.stop = FlowStop::kNonFiniteState;
        result.message = data.error.empty() ? flag : data.error;
      } else {
        result.stop = FlowStop::kIntegratorFailure;
        result.message = flag + (data.error.empty() ? "" : ": " + data.error);
      }
      break;
    }
  }
  if (!finished) {
    result.stop = FlowStop::kReachedEnd;
    result.message = "reached t_end = " + std::to_string(t_end);
  }
  result.t_final = t;
  result.z_final = as_state(y);
  result.steps = stepper->steps();
  result.rhs_evaluations = stepper->rhs_evaluations();
  if (tangents_final != nullptr) *tangents_final = tangents();
  return result;
}

}  // namespace

FlowResult integrate(const DynamicalSystem& system, const State& z0, double t_start, double t_end,
                     const std::vector<FlowEvent>& events, const FlowOptions& options) {
  return run_flow(system, z0, TangentMatrix(4, 0), t_start, t_end, events, options, nullptr,
                  nullptr);
}

VariationalResult integrate_variational(const DynamicalSystem& system, const State& z0,
                                        const TangentMatrix& tangents, double t_start, double t_end,
                                        const std::vector<FlowEvent>& events,
                                        const FlowOptions& options) {
  if (tangents.cols() < 1) {
    throw std::invalid_argument("integrate_variational: give at least one tangent column");
  }
  VariationalResult result;
  result.flow = run_flow(system, z0, tangents, t_start, t_end, events, options,
                         &result.tangents_at_events, &result.tangents_final);
  return result;
}

}  // namespace escape
