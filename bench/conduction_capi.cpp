// A C interface to the conduction problem's right-hand side and Jacobian (knudsen::conduction,
// variables ln T, z, q, nu_cum), vectorised over points the way scipy.integrate.solve_bvp calls
// them: for the side-by-side benchmark in bench/compare_scipy.py. Not part of the library.

#include <cmath>
#include <exception>
#include <span>

#include "knudsen/bvp/conduction.hpp"

using knudsen::conduction::ConductionProblem;

extern "C" {

// A problem, or null if the parameters are invalid.
void* knudsen_conduction_create(const char* theory, double nu_bar, double e, double ratio,
                                double L_over_d, const char* g0) {
  try {
    knudsen::conduction::Parameters p;
    p.theory = theory;
    p.nu_bar = nu_bar;
    p.restitution = e;
    p.temperature_ratio = ratio;
    p.L_over_d = L_over_d;
    p.radial_distribution = g0;
    return new ConductionProblem(p);
  } catch (const std::exception&) {
    return nullptr;
  }
}

void knudsen_conduction_destroy(void* problem) {
  delete static_cast<ConductionProblem*>(problem);
}

// f at m points: y and f are 4 × m, component-major (numpy's (4, m) in C order).
void knudsen_conduction_rhs(const void* problem, int m, const double* x, const double* y,
                            double* f) {
  const auto* p = static_cast<const ConductionProblem*>(problem);
  for (int k = 0; k < m; ++k) {
    double state[4], slope[4];
    for (int c = 0; c < 4; ++c) state[c] = y[c * m + k];
    p->rhs(x[k], state, slope);
    for (int c = 0; c < 4; ++c) f[c * m + k] = slope[c];
  }
}

// ∂f/∂y at m points: J is 4 × 4 × m (numpy's (4, 4, m) in C order).
void knudsen_conduction_jacobian(const void* problem, int m, const double* x, const double* y,
                                 double* J) {
  const auto* p = static_cast<const ConductionProblem*>(problem);
  for (int k = 0; k < m; ++k) {
    double state[4], slope[4], jacobian[16];
    for (int c = 0; c < 4; ++c) state[c] = y[c * m + k];
    p->rhs_jacobian(x[k], state, slope, jacobian);
    for (int r = 0; r < 16; ++r) J[r * m + k] = jacobian[r];
  }
}

// The packing fraction at z and z at ν (the variable transform), and g0's pole.
double knudsen_conduction_nu(const void* problem, double z) {
  return static_cast<const ConductionProblem*>(problem)->packing_fraction(z);
}
double knudsen_conduction_z(const void* problem, double nu) {
  return static_cast<const ConductionProblem*>(problem)->packing_variable(nu);
}
}
