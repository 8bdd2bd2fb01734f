#include <arkode/arkode_erkstep.h>
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <exception>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "escape/core/format.hpp"
#include "flow_backend.hpp"

namespace escape::detail {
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

// What the C callbacks see: the flow's hooks behind plain function pointers, so that one
// pooled integrator serves every state type (its right-hand side is fixed when it is created).
struct CallbackData {
  void* hooks = nullptr;
  bool (*rhs)(void* hooks, double t, const double* y, double* ydot, std::string* error) = nullptr;
  bool (*jacobian)(void* hooks, const double* y, SUNMatrix jac, std::string* error) = nullptr;
  bool (*event)(void* hooks, std::size_t i, double t, const double* y, double* g,
                std::string* error) = nullptr;
  std::size_t event_count = 0;
  std::vector<int> directions;
  std::string error;
};

// SUNDIALS reports through an error handler; keep its messages for TwoDofFlowResult::message
// instead of letting them reach stderr.
void error_handler(int error_code, const char* module, const char* function, char* message,
                   void* user_data) {
  auto* data = static_cast<CallbackData*>(user_data);
  if (error_code < 0 && data->error.empty()) {
    data->error = std::string(module) + "/" + function + ": " + message;
  }
}

int rhs_callback(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* data = static_cast<CallbackData*>(user_data);
  return data->rhs(data->hooks, t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot), &data->error)
             ? 0
             : -1;
}

int root_callback(sunrealtype t, N_Vector y, sunrealtype* gout, void* user_data) {
  auto* data = static_cast<CallbackData*>(user_data);
  for (std::size_t i = 0; i < data->event_count; ++i) {
    if (!data->event(data->hooks, i, t, N_VGetArrayPointer(y), &gout[i], &data->error)) return -1;
  }
  return 0;
}

int jacobian_callback(sunrealtype, N_Vector y, N_Vector, SUNMatrix jac, void* user_data, N_Vector,
                      N_Vector, N_Vector) {
  auto* data = static_cast<CallbackData*>(user_data);
  return data->jacobian(data->hooks, N_VGetArrayPointer(y), jac, &data->error) ? 0 : -1;
}

// A Jacobian into SUNDIALS' dense matrix; false where it is not finite.
template <class Matrix>
bool fill_jacobian(const Matrix& m, SUNMatrix jac) {
  if (!m.allFinite()) return false;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) SM_ELEMENT_D(jac, i, j) = m(i, j);
  }
  return true;
}

template <class Event>
std::vector<int> root_directions(const std::vector<Event>& events) {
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
    throw std::runtime_error(std::string(what) + " failed with flag " + format_number(flag));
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
    const int events = static_cast<int>(data->event_count);
    check(api_->root_init(mem_, events, events > 0 ? root_callback : nullptr), "RootInit");
    if (events > 0) {
      check(api_->root_direction(mem_, data->directions.data()), "SetRootDirection");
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

// The SUNDIALS run for any state type. Hooks give the state's length (with the tangent
// columns after it), the right-hand side, the Jacobian of the state part (BDF), the event
// values, the state of a y for the result, a description for messages and on_event / on_end
// for the tangents; Result is TwoDofFlowResult or FlowResult.
template <class Result, class Hooks, class Event>
Result run_sundials(Hooks& hooks, const double* y0, double t_start, double t_end,
                    const std::vector<Event>& events, const FlowOptions& options,
                    std::vector<double> targets, bool reuse_integrator) {
  const std::size_t output_count = targets.size();
  targets.push_back(t_end);
  CallbackData data;
  data.hooks = &hooks;
  data.rhs = [](void* h, double t, const double* y, double* ydot, std::string* error) {
    return static_cast<Hooks*>(h)->rhs(t, y, ydot, error);
  };
  data.jacobian = [](void* h, const double* y, SUNMatrix jac, std::string* error) {
    return static_cast<Hooks*>(h)->jacobian(y, jac, error);
  };
  data.event = [](void* h, std::size_t i, double t, const double* y, double* g,
                  std::string* error) { return static_cast<Hooks*>(h)->event(i, t, y, g, error); };
  data.event_count = events.size();
  data.directions = root_directions(events);

  IntegratorLease stepper(options.method, hooks.length(), reuse_integrator);
  N_Vector y = stepper->y();
  double* yv = N_VGetArrayPointer(y);
  std::copy(y0, y0 + hooks.length(), yv);
  stepper->start(options, t_start, &data);

  Result result;
  double t = t_start;
  bool finished = false;
  for (std::size_t k = 0; k < targets.size() && !finished; ++k) {
    const double target = targets[k];
    while (true) {
      const long remaining = options.max_steps - stepper->steps();
      if (remaining <= 0) {
        result.stop = FlowStop::kMaxSteps;
        result.message = "max_steps = " + format_number(options.max_steps) + " reached at " +
                         hooks.describe(t, yv);
        finished = true;
        break;
      }
      stepper->set_max_steps(remaining);
      std::string flag;
      const SolveStatus status = stepper->solve(target, &t, &flag);
      if (status == SolveStatus::kSuccess) {
        if (k < output_count) result.samples.push_back({t, hooks.state(yv)});
        break;
      }
      if (status == SolveStatus::kRoot) {
        bool terminal = false;
        const std::vector<int> info = stepper->root_info(static_cast<int>(events.size()));
        for (std::size_t i = 0; i < events.size(); ++i) {
          if (info[i] == 0) continue;
          result.events.push_back({static_cast<int>(i), events[i].name, t, hooks.state(yv)});
          hooks.on_event(yv);
          terminal = terminal || events[i].terminal;
        }
        if (terminal) {
          result.stop = FlowStop::kTerminalEvent;
          result.message =
              "terminal event '" + result.events.back().name + "' at t = " + format_number(t);
          finished = true;
          break;
        }
        continue;
      }
      finished = true;
      if (status == SolveStatus::kTooMuchWork) {
        result.stop = FlowStop::kMaxSteps;
        result.message =
            "max_steps = " + format_number(options.max_steps) + " reached (" + flag + ")";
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
    result.message = "reached t_end = " + format_number(t_end);
  }
  result.t_final = t;
  result.z_final = hooks.state(yv);
  result.steps = stepper->steps();
  result.rhs_evaluations = stepper->rhs_evaluations();
  hooks.on_end(yv);
  return result;
}

// The 2-DOF flow: y = (z, V) on fixed-size states.
struct TwoDofHooks {
  const TwoDofSystem& system;
  const std::vector<TwoDofFlowEvent>& events;
  int tangents;
  const TangentOutputs& out;

  int length() const { return 4 * (1 + tangents); }
  bool rhs(double t, const double* y, double* ydot, std::string* error) const {
    return evaluate_rhs(system, tangents, t, y, ydot, error);
  }
  bool jacobian(const double* y, SUNMatrix jac, std::string* error) const {
    try {
      return fill_jacobian(system.vector_field_jacobian(state(y)), jac);
    } catch (const std::exception& e) {
      *error = std::string("the Jacobian threw: ") + e.what();
      return false;
    }
  }
  bool event(std::size_t i, double t, const double* y, double* g, std::string* error) const {
    return event_value(events[i], t, state(y), g, error);
  }
  State state(const double* y) const { return Eigen::Map<const State>(y); }
  std::string describe(double t, const double* y) const { return detail::describe(t, state(y)); }
  TangentMap tangents_of(const double* y) const {
    return TangentMap(const_cast<double*>(y) + 4, 4, tangents);
  }
  void on_event(const double* y) const {
    if (out.at_events != nullptr) out.at_events->push_back(tangents_of(y));
  }
  void on_end(const double* y) const {
    if (out.at_end != nullptr) *out.at_end = tangents_of(y);
  }
};

// The N-DOF flow: y = (z, V), z of size D = 2N, V of `columns` tangent columns.
struct NDofHooks {
  const DynamicalSystem& system;
  const std::vector<FlowEvent>& events;
  int columns;
  std::vector<Eigen::MatrixXd>* at_events;
  Eigen::MatrixXd* at_end;
  int d = system.state_dimension();
  Eigen::MatrixXd jacobian_scratch = Eigen::MatrixXd(d, d);
  Eigen::VectorXd z = Eigen::VectorXd(d);  // the state part of y, for event functions

  int length() const { return d * (1 + columns); }
  bool rhs(double t, const double* y, double* ydot, std::string* error) {
    return evaluate_rhs<Eigen::Dynamic>(system, columns, t, y, ydot, jacobian_scratch, error);
  }
  bool jacobian(const double* y, SUNMatrix jac, std::string* error) {
    try {
      // J Hess H + dQ/dz as the 2-DOF flow takes it (vector_field_jacobian): the same Newton
      // matrices, so BDF takes the 2-DOF steps on a 2-DOF model.
      return fill_jacobian(system.vector_field_jacobian(state(y)), jac);
    } catch (const std::exception& e) {
      *error = std::string("the Jacobian threw: ") + e.what();
      return false;
    }
  }
  bool event(std::size_t i, double t, const double* y, double* g, std::string* error) {
    z = Eigen::Map<const Eigen::VectorXd>(y, d);
    return event_value_of(events[i], t, z, g, error);
  }
  Eigen::VectorXd state(const double* y) const { return Eigen::Map<const Eigen::VectorXd>(y, d); }
  std::string describe(double t, const double* y) const { return detail::describe(t, state(y)); }
  Eigen::MatrixXd tangents_of(const double* y) const {
    return Eigen::Map<const Eigen::MatrixXd>(y + d, d, columns);
  }
  void on_event(const double* y) {
    if (at_events != nullptr) at_events->push_back(tangents_of(y));
  }
  void on_end(const double* y) {
    if (at_end != nullptr) *at_end = tangents_of(y);
  }
};

}  // namespace

// ARKODE and CVODES: output times and t_end are targets of the integrator, events are its
// roots (SUNDIALS' own root finding).
TwoDofFlowResult integrate_sundials(const FlowProblem& problem, const TangentOutputs& out) {
  TwoDofHooks hooks{problem.system, problem.events, problem.tangents(), out};
  std::vector<double> y0(static_cast<std::size_t>(hooks.length()));
  as_state(y0.data()) = problem.z0;
  if (problem.tangents() > 0) TangentMap(y0.data() + 4, 4, problem.tangents()) = problem.v0;
  return run_sundials<TwoDofFlowResult>(hooks, y0.data(), problem.t_start, problem.t_end,
                                        problem.events, problem.options, problem.outputs,
                                        problem.switches.reuse_integrator);
}

FlowResult integrate_sundials(const DynamicalSystem& system, const Eigen::VectorXd& z0,
                              const Eigen::MatrixXd& tangents, double t_start, double t_end,
                              const std::vector<FlowEvent>& events, const FlowOptions& options,
                              const std::vector<double>& targets,
                              std::vector<Eigen::MatrixXd>* tangents_at_events,
                              Eigen::MatrixXd* tangents_at_end) {
  NDofHooks hooks{system, events, static_cast<int>(tangents.cols()), tangents_at_events,
                  tangents_at_end};
  Eigen::VectorXd y0(hooks.length());
  y0.head(hooks.d) = z0;
  Eigen::Map<Eigen::MatrixXd>(y0.data() + hooks.d, hooks.d, hooks.columns) = tangents;
  return run_sundials<FlowResult>(hooks, y0.data(), t_start, t_end, events, options, targets, true);
}

}  // namespace escape::detail
