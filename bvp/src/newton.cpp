#include "knudsen/bvp/newton.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <iterator>
#include <limits>
#include <type_traits>

#include <fmt/format.h>
#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_version.h>

#include "serial_vector.hpp"
#include "sundials_context.hpp"

namespace knudsen::bvp {

static_assert(std::is_same_v<sunrealtype, double>, "knudsen needs SUNDIALS built with double");

namespace {

double weighted_max(std::span<const double> v, std::span<const double> u) {
  double worst = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    worst = std::max(worst, std::abs(v[i]) / (1.0 + std::abs(u[i])));
  }
  return worst;
}

double weighted_rms(std::span<const double> v, std::span<const double> weights) {
  double sum = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) sum += (v[i] * weights[i]) * (v[i] * weights[i]);
  return std::sqrt(sum / static_cast<double>(std::max<std::size_t>(1, v.size())));
}

std::string flag_name(int flag) {
  switch (flag) {
    case KIN_SUCCESS:
      return "KIN_SUCCESS";
    case KIN_INITIAL_GUESS_OK:
      return "KIN_INITIAL_GUESS_OK";
    case KIN_STEP_LT_STPTOL:
      return "KIN_STEP_LT_STPTOL (step below tolerance)";
    case KIN_LINESEARCH_NONCONV:
      return "KIN_LINESEARCH_NONCONV (the line search found no decrease)";
    case KIN_MAXITER_REACHED:
      return "KIN_MAXITER_REACHED";
    case KIN_MXNEWT_5X_EXCEEDED:
      return "KIN_MXNEWT_5X_EXCEEDED (five maximal steps in a row)";
    case KIN_LINESEARCH_BCFAIL:
      return "KIN_LINESEARCH_BCFAIL";
    case KIN_LSETUP_FAIL:
      return "KIN_LSETUP_FAIL (singular Jacobian)";
    case KIN_LSOLVE_FAIL:
      return "KIN_LSOLVE_FAIL";
    case KIN_SYSFUNC_FAIL:
      return "KIN_SYSFUNC_FAIL";
    case KIN_FIRST_SYSFUNC_ERR:
      return "KIN_FIRST_SYSFUNC_ERR (residual not evaluable at the guess)";
    case KIN_REPTD_SYSFUNC_ERR:
      return "KIN_REPTD_SYSFUNC_ERR (residual not evaluable along the step)";
    default:
      return fmt::format("KINSOL flag {}", flag);
  }
}

#if SUNDIALS_VERSION_MAJOR < 7
void silent_kinsol_errors(int, const char*, const char*, char*, void*) {}
#endif

}  // namespace

// KINSOL drives the iteration; the linear algebra is the system's own (for the collocation
// equations: stage condensation and a band LU). KINSOL sees it through a SUNLinearSolver of
// "direct" type whose setup and solve call the system, and a placeholder SUNMatrix (KINSOL's
// matrix-based interface requires one; the factorisation lives in the system). One Impl is a
// KINSOL instance for systems of one size; Newton takes them from a pool (below).
struct Newton::Impl {
  detail::SundialsContext context;
  int size = -1;
  N_Vector u = nullptr, uscale = nullptr, fscale = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  void* kinsol = nullptr;
  std::vector<double> rhs;  // −F for a correction

  // Set for the duration of one KINSol call.
  NonlinearSystem* system = nullptr;
  std::exception_ptr error;
  // Factorisations of `system` made in this KINSol call. Counted here, not read from
  // KINGetNumJacEvals: a KINSol that returns KIN_INITIAL_GUESS_OK does so before it resets its
  // counters, which then still hold the previous call's count (on another system of the same
  // size), and a factorisation taken for this system's would be used uninitialised.
  int factorizations = 0;

  explicit Impl(int n) { prepare(n); }
  ~Impl() { release(); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void release() {
    if (kinsol) KINFree(&kinsol);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    for (N_Vector* v : {&u, &uscale, &fscale}) {
      if (*v) N_VDestroy(*v);
      *v = nullptr;
    }
    LS = nullptr;
    A = nullptr;
  }

  void prepare(int n) {
    size = n;
    rhs.resize(size);
    u = N_VNew_Serial(size, context);
    detail::use_compiled_operations(u);  // before the clones, which inherit them
    uscale = N_VClone(u);
    fscale = N_VClone(u);
    A = SUNMatNewEmpty(context);
    A->ops->getid = [](SUNMatrix) { return SUNMATRIX_CUSTOM; };
    A->ops->zero = [](SUNMatrix) { return 0; };  // the system assembles its own matrix
    A->ops->destroy = [](SUNMatrix matrix) { SUNMatFreeEmpty(matrix); };
    LS = SUNLinSolNewEmpty(context);
    LS->content = this;
    LS->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
    LS->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
    LS->ops->initialize = [](SUNLinearSolver) { return 0; };
    LS->ops->setup = [](SUNLinearSolver, SUNMatrix) { return 0; };  // done in the Jacobian call
    LS->ops->solve = &Impl::kinsol_solve;
    LS->ops->free = [](SUNLinearSolver solver) {
      SUNLinSolFreeEmpty(solver);
      return 0;
    };
    kinsol = KINCreate(context);
    KINInit(kinsol, &Impl::kinsol_residual, u);
    KINSetUserData(kinsol, this);
    KINSetLinearSolver(kinsol, LS, A);
    KINSetJacFn(kinsol, &Impl::kinsol_jacobian);
    KINSetMaxSetupCalls(kinsol, 1);  // a fresh Jacobian every step: quadratic convergence
#if SUNDIALS_VERSION_MAJOR < 7
    KINSetErrHandlerFn(kinsol, silent_kinsol_errors, nullptr);
#endif
  }

  static std::span<double> view(N_Vector v) {
    return {N_VGetArrayPointer(v), static_cast<std::size_t>(N_VGetLength(v))};
  }

  // x = −J⁻¹ b with the current factorisation.
  void newton_correction(NonlinearSystem& s, std::span<const double> b, std::span<double> x) {
    for (std::size_t i = 0; i < b.size(); ++i) rhs[i] = -b[i];
    s.solve(rhs, x);
  }

  static int kinsol_residual(N_Vector x, N_Vector F, void* data) {
    auto* self = static_cast<Impl*>(data);
    try {
      return self->system->residual(view(x), view(F)) ? 0 : 1;  // 1: recoverable, shorten the step
    } catch (...) {
      self->error = std::current_exception();
      return -1;
    }
  }

  static int kinsol_jacobian(N_Vector x, N_Vector, SUNMatrix, void* data, N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(data);
    try {
      if (!self->system->factor(view(x))) return -1;  // not evaluable or singular
      ++self->factorizations;
      return 0;
    } catch (...) {
      self->error = std::current_exception();
      return -1;
    }
  }

  static int kinsol_solve(SUNLinearSolver solver, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
    auto* self = static_cast<Impl*>(solver->content);
    try {
      self->system->solve(view(b), view(x));
      return 0;
    } catch (...) {
      self->error = std::current_exception();
      return -1;
    }
  }

  // KINSOL's line-search Newton from u. True if it returned an iterate it calls a solution (which
  // the caller still checks); u holds KINSOL's last iterate either way.
  bool run_kinsol(NonlinearSystem& s, std::vector<double>& x, const NewtonOptions& options,
                  NewtonReport& report, int& flag) {
    std::copy(x.begin(), x.end(), view(u).begin());
    auto us = view(uscale);
    for (int i = 0; i < size; ++i) us[i] = 1.0 / (1.0 + std::abs(x[i]));
    s.residual_weights(x, view(fscale));
    KINSetNumMaxIters(kinsol, options.kinsol_max_iterations > 0
                                  ? std::min(options.kinsol_max_iterations, options.max_iterations)
                                  : options.max_iterations);
    KINSetFuncNormTol(kinsol, options.tolerance);
    KINSetScaledStepTol(kinsol, 1e-3 * options.tolerance);
    system = &s;
    error = nullptr;
    factorizations = 0;
    flag = KINSol(kinsol, u, KIN_LINESEARCH, uscale, fscale);
    system = nullptr;
    if (error) std::rethrow_exception(error);
    long iterations = 0;
    if (flag != KIN_INITIAL_GUESS_OK) KINGetNumNonlinSolvIters(kinsol, &iterations);
    report.iterations += static_cast<int>(iterations);
    report.jacobians += factorizations;
    const auto result = view(u);
    std::copy(result.begin(), result.end(), x.begin());
    return flag >= 0;
  }
};

// KINSOL instances kept for reuse, by size. Creating one (KINCreate, KINInit's work vectors, the
// wrappers) and freeing it cost about 16 thousand instructions; a small conduction solve (Fig.
// 8c) meets three sizes of system, and those set-ups were 15% of it. A sweep or continuation
// meets the same sizes again and again. Per thread, the few most recently returned, and only small
// ones: a large system's solve dwarfs its set-up, and its vectors are not worth keeping.
struct Newton::Pool {
  static constexpr std::size_t capacity = 4;
  static constexpr int largest_kept = 1 << 14;  // unknowns (KINSOL keeps about 8 vectors)
  std::vector<std::unique_ptr<Impl>> kept;
  // Set when the thread's pool is destroyed (at thread exit), for a Newton that outlives it.
  static thread_local bool gone;

  ~Pool() { gone = true; }

  std::unique_ptr<Impl> take(int size) {
    for (auto it = kept.rbegin(); it != kept.rend(); ++it) {
      if ((*it)->size == size) {
        std::unique_ptr<Impl> found = std::move(*it);
        kept.erase(std::next(it).base());
        return found;
      }
    }
    return std::make_unique<Impl>(size);
  }
  void give(std::unique_ptr<Impl> done) {
    if (!done || done->size > largest_kept) return;
    if (kept.size() == capacity) kept.erase(kept.begin());  // the least recently returned
    kept.push_back(std::move(done));
  }
};
thread_local bool Newton::Pool::gone = false;

Newton::Pool& Newton::pool() {
  static thread_local Pool instances;
  return instances;
}

Newton::Impl& Newton::instance(int size) {
  if (!impl_ || impl_->size != size) {
    if (Pool::gone) {
      impl_ = std::make_unique<Impl>(size);
    } else {
      if (impl_) pool().give(std::move(impl_));
      impl_ = pool().take(size);
    }
  }
  return *impl_;
}

Newton::Newton() = default;
Newton::~Newton() {
  if (impl_ && !Pool::gone) pool().give(std::move(impl_));
}

bool Newton::solve_linear(NonlinearSystem& system, std::span<const double> u,
                          std::span<double> rhs) {
  if (!system.factor(u)) return false;
  std::vector<double> b(rhs.begin(), rhs.end());
  system.solve(b, rhs);
  return true;
}

namespace {

// Deuflhard's NLEQ-ERR (Newton Methods for Nonlinear Problems, 2004, Sec. 3.3), error-based
// damping with the restricted monotonicity test. `factor` and `correction` wrap the system's linear
// solver.
template <class Factor, class Correction>
bool damped_newton(NonlinearSystem& system, std::vector<double>& u, const NewtonOptions& options,
                   double initial_damping, NewtonReport& report, Factor&& factor,
                   Correction&& correction) {
  const std::size_t N = u.size();
  std::vector<double> F(N), dx(N), dx_bar(N), trial(N), weights(N), difference(N), F_trial(N);
  if (!system.residual(u, F)) {
    report.failure = "the residual cannot be evaluated at the initial iterate";
    return false;
  }
  if (!factor(u)) {
    report.failure = "the Jacobian is singular at the initial iterate";
    return false;
  }
  ++report.jacobians;
  correction(F, dx);
  double lambda = initial_damping;
  for (int k = 0; k < options.max_iterations; ++k) {
    for (std::size_t i = 0; i < N; ++i) weights[i] = 1.0 / (1.0 + std::abs(u[i]));
    report.correction = weighted_max(dx, u);
    if (report.correction <= options.tolerance) {
      for (std::size_t i = 0; i < N; ++i) u[i] += dx[i];
      if (system.residual(u, F)) return true;
      for (std::size_t i = 0; i < N; ++i) u[i] -= dx[i];
    }
    const double norm_dx = weighted_rms(dx, weights);
    bool raised = false;
    double norm_dx_bar = 0.0;
    for (;;) {
      if (lambda < options.min_damping) {
        report.failure = fmt::format(
            "damped Newton: the damping factor fell below {:.0e} at iteration {} (last "
            "correction {:.2e}): Newton does not converge from this iterate",
            options.min_damping, k + 1, report.correction);
        return false;
      }
      for (std::size_t i = 0; i < N; ++i) trial[i] = u[i] + lambda * dx[i];
      if (!system.residual(trial, F_trial)) {
        lambda *= 0.5;  // outside the domain: shorten
        continue;
      }
      correction(F_trial, dx_bar);  // simplified Newton correction, old Jacobian
      norm_dx_bar = weighted_rms(dx_bar, weights);
      const double theta = norm_dx_bar / norm_dx;
      for (std::size_t i = 0; i < N; ++i) difference[i] = dx_bar[i] - (1.0 - lambda) * dx[i];
      const double mu_prime = 0.5 * norm_dx * lambda * lambda / weighted_rms(difference, weights);
      if (!(theta < 1.0 - lambda / 4.0)) {  // monotonicity test failed: reduce
        if (lambda == 1.0 && report.correction <= options.stagnation_tolerance) {
          system.residual(u, F);  // round-off level: u is as good as it gets
          return true;
        }
        lambda = std::min(mu_prime, 0.5 * lambda);
        if (!std::isfinite(lambda)) lambda = 0.0;
        continue;
      }
      const double lambda_next = std::min(1.0, mu_prime);
      if (lambda == 1.0 && lambda_next == 1.0 && weighted_max(dx_bar, trial) <= options.tolerance) {
        for (std::size_t i = 0; i < N; ++i) u[i] = trial[i] + dx_bar[i];
        report.correction = weighted_max(dx_bar, trial);
        ++report.iterations;
        if (system.residual(u, F)) return true;
        u = trial;
        system.residual(u, F);
        return true;
      }
      if (lambda_next >= 4.0 * lambda && !raised) {  // the prediction was far too cautious
        lambda = lambda_next;
        raised = true;
        continue;
      }
      break;
    }
    ++report.iterations;
    u = trial;
    F = F_trial;
    std::vector<double> dx_previous = dx;
    if (!factor(u)) {
      report.failure =
          fmt::format("damped Newton: the Jacobian is singular at iteration {}", k + 1);
      return false;
    }
    ++report.jacobians;
    correction(F, dx);
    // predicted damping for the next step
    for (std::size_t i = 0; i < N; ++i) difference[i] = dx_bar[i] - dx[i];
    const double mu = weighted_rms(dx_previous, weights) * norm_dx_bar /
                      (weighted_rms(difference, weights) * weighted_rms(dx, weights)) * lambda;
    lambda = std::isfinite(mu) ? std::min(1.0, mu) : 1.0;
  }
  report.failure = fmt::format(
      "damped Newton: no convergence in {} iterations (last correction "
      "{:.2e})",
      options.max_iterations, report.correction);
  return false;
}

}  // namespace

NewtonReport Newton::solve(NonlinearSystem& system, std::vector<double>& u,
                           const NewtonOptions& options) {
  Impl& impl = instance(system.size());
  NewtonReport report;
  const std::vector<double> initial = u;
  const std::size_t N = u.size();
  const auto factor = [&](std::span<const double> x) { return system.factor(x); };
  const auto correction = [&](std::span<const double> F, std::span<double> dx) {
    impl.newton_correction(system, F, dx);
  };

  std::string kinsol_failure;
  if (options.use_kinsol) {
    int flag = 0;
    if (impl.run_kinsol(system, u, options, report, flag)) {
      // Accept KINSOL's iterate only if one more simplified Newton correction is below tolerance.
      std::vector<double> F(N), dx(N);
      if (system.residual(u, F)) {
        bool factored = impl.factorizations > 0;  // KINSOL's last factorisation, of this system
        if (!factored) {
          factored = factor(u);
          if (factored) ++report.jacobians;
        }
        if (factored) {
          correction(F, dx);
          report.correction = weighted_max(dx, u);
          if (report.correction <= options.tolerance) {
            // Within tolerance: keep KINSOL's iterate, whose residual the system holds.
            report.converged = true;
            report.method = "kinsol";
            return report;
          }
        }
      }
      kinsol_failure = fmt::format("KINSOL stopped ({}) with a correction of {:.2e} left",
                                   flag_name(flag), report.correction);
    } else {
      kinsol_failure = fmt::format("KINSOL failed: {}", flag_name(flag));
    }
    // Continue from KINSOL's iterate if it is better than the start, else from the start.
    std::vector<double> F(N), w(N);
    bool keep = system.residual(u, F);
    if (keep) {
      system.residual_weights(u, w);
      double reached = 0.0;
      for (std::size_t i = 0; i < N; ++i) reached = std::max(reached, std::abs(F[i] * w[i]));
      std::vector<double> F0(N), w0(N);
      double start = std::numeric_limits<double>::infinity();
      if (system.residual(initial, F0)) {
        system.residual_weights(initial, w0);
        start = 0.0;
        for (std::size_t i = 0; i < N; ++i) start = std::max(start, std::abs(F0[i] * w0[i]));
      }
      keep = reached < start;
    }
    if (!keep) u = initial;
  }
  for (double damping : {1.0, 0.01}) {
    std::vector<double> x = u;
    if (damped_newton(system, x, options, damping, report, factor, correction)) {
      u = std::move(x);
      report.converged = true;
      report.method = "damped newton";
      report.failure.clear();
      return report;
    }
  }
  if (!kinsol_failure.empty()) report.failure = kinsol_failure + "; " + report.failure;
  u = initial;
  return report;
}

}  // namespace knudsen::bvp
