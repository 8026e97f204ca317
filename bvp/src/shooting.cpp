#include "knudsen/bvp/shooting.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <cvodes/cvodes.h>
#include <cvodes/cvodes_ls.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_version.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "band_lu.hpp"
#include "knudsen/common/error.hpp"
#include "serial_vector.hpp"
#include "sundials_context.hpp"

namespace knudsen::bvp {

namespace {

// y' = f(x, y) from one point to another with CVODES (BDF, dense Newton with the problem's ∂f/∂y),
// optionally with the sensitivities of the end value to the start value.
class Integrator {
 public:
  Integrator(const Problem& problem, double tolerance)
      : problem_(&problem),
        n_(problem.components()),
        jacobian_(static_cast<std::size_t>(n_ * n_)),
        slope_(static_cast<std::size_t>(n_)) {
    y_ = N_VNew_Serial(n_, context_);
    detail::use_compiled_operations(y_);
    A_ = SUNDenseMatrix(n_, n_, context_);
    LS_ = SUNLinSol_Dense(y_, A_, context_);
    cvode_ = CVodeCreate(CV_BDF, context_);
    CVodeInit(cvode_, &Integrator::right_hand_side, problem.left_end(), y_);
    CVodeSetUserData(cvode_, this);
    CVodeSStolerances(cvode_, tolerance, tolerance);
    CVodeSetLinearSolver(cvode_, LS_, A_);
    CVodeSetJacFn(cvode_, &Integrator::jacobian);
    CVodeSetMaxNumSteps(cvode_, 100000);
#if SUNDIALS_VERSION_MAJOR < 7
    // a failed integration is reported by the caller (or retried by Newton), not printed
    CVodeSetErrHandlerFn(
        cvode_, [](int, const char*, const char*, char*, void*) {}, nullptr);
#endif
  }
  ~Integrator() {
    if (sensitivities_) N_VDestroyVectorArray(sensitivities_, n_);
    CVodeFree(&cvode_);
    SUNLinSolFree(LS_);
    SUNMatDestroy(A_);
    N_VDestroy(y_);
  }
  Integrator(const Integrator&) = delete;
  Integrator& operator=(const Integrator&) = delete;

  // Starts at (x0, y0); with `sensitive`, also ∂y/∂y0 from the identity.
  void start(double x0, const double* y0, bool sensitive) {
    std::copy(y0, y0 + n_, N_VGetArrayPointer(y_));
    CVodeReInit(cvode_, x0, y_);
    if (sensitive) {
      if (!sensitivities_) {
        sensitivities_ = N_VCloneVectorArray(n_, y_);
        identity();
        CVodeSensInit(cvode_, n_, CV_SIMULTANEOUS, &Integrator::sensitivity_rhs, sensitivities_);
        CVodeSensEEtolerances(cvode_);
        // in the error control: a growing mode the state does not show would otherwise go
        // unresolved in the Jacobian (T2 at eps = 1e-3 did not converge without)
        CVodeSetSensErrCon(cvode_, SUNTRUE);
      } else {
        identity();
        CVodeSensReInit(cvode_, CV_SIMULTANEOUS, sensitivities_);
      }
    } else if (sensitivities_) {
      CVodeSensToggleOff(cvode_);
    }
  }
  // Integrates to x (not beyond `stop`), writes y(x); with sensitivities, G = ∂y(x)/∂y0 (n × n,
  // row-major). False if CVODES gives up or y is not finite.
  bool to(double x, double stop, double* y, double* G = nullptr) {
    CVodeSetStopTime(cvode_, stop);
    sunrealtype reached = 0.0;
    if (CVode(cvode_, x, y_, &reached, CV_NORMAL) < 0) return false;
    const double* state = N_VGetArrayPointer(y_);
    std::copy(state, state + n_, y);
    if (G) {
      CVodeGetSens(cvode_, &reached, sensitivities_);
      for (int q = 0; q < n_; ++q) {
        const double* column = N_VGetArrayPointer(sensitivities_[q]);
        for (int p = 0; p < n_; ++p) G[p * n_ + q] = column[p];
      }
    }
    return std::all_of(y, y + n_, [](double v) { return std::isfinite(v); });
  }

 private:
  void identity() {
    for (int q = 0; q < n_; ++q) {
      double* column = N_VGetArrayPointer(sensitivities_[q]);
      for (int p = 0; p < n_; ++p) column[p] = p == q ? 1.0 : 0.0;
    }
  }
  static int right_hand_side(sunrealtype x, N_Vector y, N_Vector dy, void* data) {
    auto* self = static_cast<Integrator*>(data);
    self->problem_->rhs(x, std::span<const double>(N_VGetArrayPointer(y), self->n_),
                        std::span<double>(N_VGetArrayPointer(dy), self->n_));
    const double* slope = N_VGetArrayPointer(dy);
    for (int c = 0; c < self->n_; ++c) {
      if (!std::isfinite(slope[c])) return 1;  // recoverable: CVODES retries with a smaller step
    }
    return 0;
  }
  void evaluate_jacobian(double x, N_Vector y) {
    problem_->rhs_jacobian(x, std::span<const double>(N_VGetArrayPointer(y), n_), slope_,
                           jacobian_);
  }
  static int jacobian(sunrealtype x, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector,
                      N_Vector, N_Vector) {
    auto* self = static_cast<Integrator*>(data);
    self->evaluate_jacobian(x, y);
    const int n = self->n_;
    for (int j = 0; j < n; ++j) {
      double* column = SUNDenseMatrix_Column(J, j);
      for (int i = 0; i < n; ++i) column[i] = self->jacobian_[i * n + j];
    }
    return 0;
  }
  // s_q' = ∂f/∂y s_q for every column q of ∂y/∂y0.
  static int sensitivity_rhs(int count, sunrealtype x, N_Vector y, N_Vector, N_Vector* s,
                             N_Vector* ds, void* data, N_Vector, N_Vector) {
    auto* self = static_cast<Integrator*>(data);
    self->evaluate_jacobian(x, y);
    const int n = self->n_;
    for (int q = 0; q < count; ++q) {
      const double* column = N_VGetArrayPointer(s[q]);
      double* out = N_VGetArrayPointer(ds[q]);
      for (int i = 0; i < n; ++i) {
        double sum = 0.0;
        for (int j = 0; j < n; ++j) sum += self->jacobian_[i * n + j] * column[j];
        out[i] = sum;
      }
    }
    return 0;
  }

  const Problem* problem_;
  int n_;
  std::vector<double> jacobian_, slope_;
  detail::SundialsContext context_;
  N_Vector y_ = nullptr;
  N_Vector* sensitivities_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver LS_ = nullptr;
  void* cvode_ = nullptr;
};

// The multiple-shooting equations and their band Jacobian (see shooting.hpp).
class ShootingSystem final : public NonlinearSystem {
 public:
  ShootingSystem(const Problem& problem, std::vector<double> nodes, double tolerance)
      : problem_(&problem),
        nodes_(std::move(nodes)),
        n_(problem.components()),
        k_(problem.left_conditions()),
        M_(static_cast<int>(nodes_.size()) - 1),
        shape_{static_cast<long>(n_) * (M_ + 1), k_ + n_ - 1, 2 * n_ - 1 - k_},
        integrator_(problem, tolerance),
        band_(static_cast<std::size_t>(shape_.storage())),
        pivots_(static_cast<std::size_t>(shape_.size)),
        end_(static_cast<std::size_t>(n_)),
        G_(static_cast<std::size_t>(n_ * n_)),
        boundary_(static_cast<std::size_t>(std::max(1, std::max(k_, n_ - k_) * n_))),
        F_(static_cast<std::size_t>(size())) {}

  int size() const override { return n_ * (M_ + 1); }
  bool residual(std::span<const double> u, std::span<double> F) override {
    return evaluate(u, F, false);
  }
  bool factor(std::span<const double> u) override {
    std::fill(band_.begin(), band_.end(), 0.0);
    if (!evaluate(u, F_, true)) return false;
    if (k_ > 0) {
      problem_->left_boundary_jacobian(u.first(n_), boundary_);
      for (int r = 0; r < k_; ++r)
        for (int q = 0; q < n_; ++q) at(r, q) = boundary_[r * n_ + q];
    }
    if (n_ - k_ > 0) {
      problem_->right_boundary_jacobian(u.subspan(M_ * n_, n_), boundary_);
      for (int r = 0; r < n_ - k_; ++r)
        for (int q = 0; q < n_; ++q) at(k_ + M_ * n_ + r, M_ * n_ + q) = boundary_[r * n_ + q];
    }
    return detail::band_factor(shape_, band_, pivots_);
  }
  void solve(std::span<const double> b, std::span<double> x) override {
    std::copy(b.begin(), b.end(), x.begin());
    detail::band_solve(shape_, band_, pivots_, x);
  }
  // Continuity rows in units of the value they join, boundary rows as given.
  void residual_weights(std::span<const double> u, std::span<double> weights) override {
    std::fill(weights.begin(), weights.end(), 1.0);
    for (int i = 0; i < M_; ++i)
      for (int c = 0; c < n_; ++c)
        weights[k_ + i * n_ + c] = 1.0 / (1.0 + std::abs(u[(i + 1) * n_ + c]));
  }

 private:
  double& at(long row, long column) {
    return band_[static_cast<std::size_t>(column * shape_.leading_dimension() +
                                          shape_.stored_upper() + row - column)];
  }
  bool evaluate(std::span<const double> u, std::span<double> F, bool jacobian) {
    if (!std::all_of(u.begin(), u.end(), [](double v) { return std::isfinite(v); })) return false;
    problem_->left_boundary(u.first(n_), F.first(k_));
    for (int i = 0; i < M_; ++i) {
      integrator_.start(nodes_[i], u.data() + i * n_, jacobian);
      if (!integrator_.to(nodes_[i + 1], nodes_[i + 1], end_.data(),
                          jacobian ? G_.data() : nullptr)) {
        return false;
      }
      for (int c = 0; c < n_; ++c) F[k_ + i * n_ + c] = end_[c] - u[(i + 1) * n_ + c];
      if (jacobian) {
        const long row0 = k_ + static_cast<long>(i) * n_;
        for (int p = 0; p < n_; ++p) {
          for (int q = 0; q < n_; ++q) at(row0 + p, i * n_ + q) = G_[p * n_ + q];
          at(row0 + p, (i + 1) * n_ + p) = -1.0;
        }
      }
    }
    problem_->right_boundary(u.subspan(M_ * n_, n_), F.subspan(k_ + M_ * n_, n_ - k_));
    return std::all_of(F.begin(), F.end(), [](double v) { return std::isfinite(v); });
  }

  const Problem* problem_;
  std::vector<double> nodes_;
  int n_, k_, M_;
  detail::BandShape shape_;
  Integrator integrator_;
  std::vector<double> band_;
  std::vector<long> pivots_;
  std::vector<double> end_, G_, boundary_, F_;
};

}  // namespace

ShootingCheck shooting_check(const Problem& problem, const Solution& solution,
                             double integration_tolerance) {
  const int n = solution.components();
  Integrator integrator(problem, integration_tolerance);
  const auto& mesh = solution.mesh();
  std::vector<double> end(static_cast<std::size_t>(n));
  ShootingCheck check;
  for (int i = 0; i < solution.intervals(); ++i) {
    integrator.start(mesh[i], solution.node(i).data(), false);
    double mismatch = std::numeric_limits<double>::infinity();
    if (integrator.to(mesh[i + 1], mesh[i + 1], end.data())) {
      mismatch = 0.0;
      const auto target = solution.node(i + 1);
      for (int c = 0; c < n; ++c) {
        mismatch = std::max(mismatch, std::abs(end[c] - target[c]) / (1.0 + std::abs(target[c])));
      }
    } else {
      ++check.failed_intervals;
    }
    check.sum_mismatch += mismatch;
    if (!(mismatch <= check.max_mismatch)) {
      check.max_mismatch = mismatch;
      check.worst_x = mesh[i + 1];
    }
  }
  return check;
}

ShootingSolution solve_by_shooting(const Problem& problem, const std::vector<double>& nodes,
                                   const std::function<void(double, std::span<double>)>& guess,
                                   const ShootingOptions& options) {
  const int n = problem.components();
  if (nodes.size() < 2) throw InputError("shooting needs at least two nodes");
  for (std::size_t i = 0; i + 1 < nodes.size(); ++i) {
    if (!(nodes[i + 1] > nodes[i])) {
      throw InputError(fmt::format("shooting nodes must increase strictly (node {}: {} after {})",
                                   i + 1, nodes[i + 1], nodes[i]));
    }
  }
  if (!(options.integration_tolerance > 0.0)) {
    throw InputError(fmt::format("the integration tolerance must be positive, got {}",
                                 options.integration_tolerance));
  }
  ShootingSystem system(problem, nodes, options.integration_tolerance);
  std::vector<double> u(nodes.size() * static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    guess(nodes[i], std::span<double>(u.data() + i * n, static_cast<std::size_t>(n)));
  }
  // The integrator's end values are not smooth in the start values below its own tolerance (its
  // step choices change with them), so Newton cannot resolve the continuity equations finer than
  // that: its tolerance is at least the integration tolerance, and it stops at a correction of ten
  // times that once the steps stop contracting.
  NewtonOptions newton_options = options.newton;
  newton_options.tolerance = std::max(newton_options.tolerance, options.integration_tolerance);
  newton_options.stagnation_tolerance =
      std::max(newton_options.stagnation_tolerance, 10.0 * options.integration_tolerance);
  Newton newton;
  ShootingSolution solution;
  solution.report = newton.solve(system, u, newton_options);
  if (!solution.report.converged) {
    throw SolverError(fmt::format("multiple shooting on {} intervals did not converge: {}",
                                  nodes.size() - 1, solution.report.failure));
  }
  solution.nodes = nodes;
  solution.values = std::move(u);
  solution.components = n;
  return solution;
}

std::vector<double> shooting_values(const Problem& problem, const ShootingSolution& solution,
                                    const std::vector<double>& xs, double integration_tolerance) {
  const int n = solution.components;
  const auto& nodes = solution.nodes;
  Integrator integrator(problem, integration_tolerance);
  std::vector<double> values(xs.size() * static_cast<std::size_t>(n));
  std::size_t k = 0;
  for (std::size_t i = 0; i + 1 < nodes.size() && k < xs.size(); ++i) {
    const bool last = i + 2 == nodes.size();
    if (!(xs[k] < nodes[i + 1] || last)) continue;
    integrator.start(nodes[i], solution.node(static_cast<int>(i)).data(), false);
    for (; k < xs.size() && (xs[k] < nodes[i + 1] || last); ++k) {
      double* out = values.data() + k * n;
      if (xs[k] <= nodes[i]) {
        std::copy_n(solution.node(static_cast<int>(i)).data(), n, out);
      } else if (!integrator.to(xs[k], nodes[i + 1], out)) {
        throw SolverError(fmt::format("the integrator failed on the way to x = {}", xs[k]));
      }
    }
  }
  return values;
}

}  // namespace knudsen::bvp
