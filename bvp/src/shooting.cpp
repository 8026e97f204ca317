#include "knudsen/bvp/shooting.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <cvodes/cvodes.h>
#include <cvodes/cvodes_ls.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "sundials_context.hpp"

namespace knudsen::bvp {

namespace {

struct Integrand {
  const Problem* problem;
  int n;
  std::vector<double> jacobian;
};

int right_hand_side(sunrealtype x, N_Vector y, N_Vector dy, void* data) {
  auto* self = static_cast<Integrand*>(data);
  const std::span<const double> state(N_VGetArrayPointer(y), self->n);
  const std::span<double> slope(N_VGetArrayPointer(dy), self->n);
  self->problem->rhs(x, state, slope);
  for (double v : slope) {
    if (!std::isfinite(v)) return 1;  // recoverable: CVODES retries with a smaller step
  }
  return 0;
}

int jacobian(sunrealtype x, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector,
             N_Vector) {
  auto* self = static_cast<Integrand*>(data);
  const int n = self->n;
  std::vector<double> f(n);
  self->problem->rhs_jacobian(x, std::span<const double>(N_VGetArrayPointer(y), n), f,
                              self->jacobian);
  for (int j = 0; j < n; ++j) {
    double* column = SUNDenseMatrix_Column(J, j);
    for (int i = 0; i < n; ++i) column[i] = self->jacobian[i * n + j];
  }
  return 0;
}

}  // namespace

ShootingCheck shooting_check(const Problem& problem, const Solution& solution,
                             double integration_tolerance) {
  const int n = solution.components();
  const detail::SundialsContext context;
  Integrand integrand{&problem, n, std::vector<double>(n * n)};
  N_Vector y = N_VNew_Serial(n, context);
  SUNMatrix A = SUNDenseMatrix(n, n, context);
  SUNLinearSolver LS = SUNLinSol_Dense(y, A, context);
  void* cvode = CVodeCreate(CV_BDF, context);
  const auto& mesh = solution.mesh();
  double* state = N_VGetArrayPointer(y);
  std::copy(solution.node(0).begin(), solution.node(0).end(), state);
  CVodeInit(cvode, right_hand_side, mesh[0], y);
  CVodeSetUserData(cvode, &integrand);
  CVodeSStolerances(cvode, integration_tolerance, integration_tolerance);
  CVodeSetLinearSolver(cvode, LS, A);
  CVodeSetJacFn(cvode, jacobian);
  CVodeSetMaxNumSteps(cvode, 100000);

  ShootingCheck check;
  for (int i = 0; i < solution.intervals(); ++i) {
    std::copy(solution.node(i).begin(), solution.node(i).end(), state);
    CVodeReInit(cvode, mesh[i], y);
    CVodeSetStopTime(cvode, mesh[i + 1]);
    sunrealtype reached = mesh[i];
    const int flag = CVode(cvode, mesh[i + 1], y, &reached, CV_NORMAL);
    double mismatch = std::numeric_limits<double>::infinity();
    if (flag >= 0) {
      mismatch = 0.0;
      const auto target = solution.node(i + 1);
      for (int c = 0; c < n; ++c) {
        mismatch = std::max(mismatch, std::abs(state[c] - target[c]) / (1.0 + std::abs(target[c])));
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
  CVodeFree(&cvode);
  SUNLinSolFree(LS);
  SUNMatDestroy(A);
  N_VDestroy(y);
  return check;
}

}  // namespace knudsen::bvp
