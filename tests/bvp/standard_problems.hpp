#pragma once
// Standard BVP test problems with exact solutions (../shared/notes/solver-lessons.md; the T-numbers
// are those of the Cash test set, https://archimede.dm.uniba.it/~bvpsolvers/testsetbvpsolvers),
// each written as a first-order system y1 = y, y2 = y' with the exact Jacobian.

#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <span>
#include <string>

#include "knudsen/bvp/problem.hpp"

namespace knudsen::testing {

struct StandardProblem {
  std::string name;
  std::shared_ptr<bvp::Problem> problem;
  std::function<double(double)> exact;        // y(x)
  std::function<double(double)> exact_slope;  // y'(x)
  std::function<void(double, std::span<double>)> guess;
};

// y'' = acceleration(x, y, y') with y(a) = ya, y(b) = yb; `partials` gives ∂/∂y and ∂/∂y'.
inline std::shared_ptr<bvp::Problem> second_order(
    double a, double b, double ya, double yb,
    std::function<double(double, double, double)> acceleration,
    std::function<void(double, double, double, double&, double&)> partials) {
  bvp::ProblemFunctions p;
  p.components = 2;
  p.left_end = a;
  p.right_end = b;
  p.left_conditions = 1;
  p.rhs = [acceleration](double x, std::span<const double> y, std::span<double> f) {
    f[0] = y[1];
    f[1] = acceleration(x, y[0], y[1]);
  };
  p.rhs_jacobian = [acceleration, partials](double x, std::span<const double> y,
                                            std::span<double> f, std::span<double> J) {
    f[0] = y[1];
    f[1] = acceleration(x, y[0], y[1]);
    J[0] = 0.0;
    J[1] = 1.0;
    partials(x, y[0], y[1], J[2], J[3]);
  };
  p.left_boundary = [ya](std::span<const double> y, std::span<double> g) { g[0] = y[0] - ya; };
  p.right_boundary = [yb](std::span<const double> y, std::span<double> g) { g[0] = y[0] - yb; };
  p.left_boundary_jacobian = [](std::span<const double>, std::span<double> dg) {
    dg[0] = 1.0;
    dg[1] = 0.0;
  };
  p.right_boundary_jacobian = [](std::span<const double>, std::span<double> dg) {
    dg[0] = 1.0;
    dg[1] = 0.0;
  };
  return std::make_shared<bvp::FunctionProblem>(p);
}

// The straight line between the boundary values, as a guess.
inline std::function<void(double, std::span<double>)> linear_guess(double a, double b, double ya,
                                                                   double yb) {
  return [=](double x, std::span<double> y) {
    y[0] = ya + (yb - ya) * (x - a) / (b - a);
    y[1] = (yb - ya) / (b - a);
  };
}

// T1: εy'' = y on [0, 1], y(0) = 1, y(1) = 0.
inline StandardProblem t1(double eps) {
  const double r = 1.0 / std::sqrt(eps);
  const double scale = 1.0 - std::exp(-2.0 * r);
  return {"T1",
          second_order(
              0, 1, 1, 0, [eps](double, double y, double) { return y / eps; },
              [eps](double, double, double, double& dy, double& dp) {
                dy = 1.0 / eps;
                dp = 0.0;
              }),
          [=](double x) { return (std::exp(-x * r) - std::exp((x - 2) * r)) / scale; },
          [=](double x) { return -r * (std::exp(-x * r) + std::exp((x - 2) * r)) / scale; },
          linear_guess(0, 1, 1, 0)};
}

// T2: εy'' = y' on [0, 1], y(0) = 1, y(1) = 0.
inline StandardProblem t2(double eps) {
  const double scale = -std::expm1(-1.0 / eps);
  return {"T2",
          second_order(
              0, 1, 1, 0, [eps](double, double, double p) { return p / eps; },
              [eps](double, double, double, double& dy, double& dp) {
                dy = 0.0;
                dp = 1.0 / eps;
              }),
          [=](double x) { return -std::expm1((x - 1) / eps) / scale; },
          [=](double x) { return -std::exp((x - 1) / eps) / (eps * scale); },
          linear_guess(0, 1, 1, 0)};
}

// T4: εy'' + y' − (1 + ε)y = 0 on [−1, 1].
inline StandardProblem t4(double eps) {
  const double ya = 1 + std::exp(-2.0), yb = 1 + std::exp(-2 * (1 + eps) / eps);
  const double k = (1 + eps) / eps;
  return {
      "T4",
      second_order(
          -1, 1, ya, yb, [eps](double, double y, double p) { return ((1 + eps) * y - p) / eps; },
          [eps](double, double, double, double& dy, double& dp) {
            dy = (1 + eps) / eps;
            dp = -1.0 / eps;
          }),
      [=](double x) { return std::exp(x - 1) + std::exp(-k * (1 + x)); },
      [=](double x) { return std::exp(x - 1) - k * std::exp(-k * (1 + x)); },
      linear_guess(-1, 1, ya, yb)};
}

// T6: εy'' + xy' = −επ² cos πx − πx sin πx on [−1, 1] (an interior shock layer at x = 0).
inline StandardProblem t6(double eps) {
  constexpr double pi = std::numbers::pi;
  const double s = std::sqrt(2 * eps);
  const double scale = std::erf(1 / s);
  return {"T6",
          second_order(
              -1, 1, -2, 0,
              [eps](double x, double, double p) {
                return (-eps * pi * pi * std::cos(pi * x) - pi * x * std::sin(pi * x) - x * p) /
                       eps;
              },
              [eps](double x, double, double, double& dy, double& dp) {
                dy = 0.0;
                dp = -x / eps;
              }),
          [=](double x) { return std::cos(pi * x) + std::erf(x / s) / scale; },
          [=](double x) {
            return -pi * std::sin(pi * x) +
                   2 / std::sqrt(pi) * std::exp(-x * x / (s * s)) / (s * scale);
          },
          linear_guess(-1, 1, -2, 0)};
}

// T9: (ε + x²)y'' + 4xy' + 2y = 0 on [−1, 1], y(±1) = 1/(1 + ε): passes a residual test with a
// large true error on coarse meshes.
inline StandardProblem t9(double eps) {
  const double yb = 1 / (1 + eps);
  return {"T9",
          second_order(
              -1, 1, yb, yb,
              [eps](double x, double y, double p) { return -(4 * x * p + 2 * y) / (eps + x * x); },
              [eps](double x, double, double, double& dy, double& dp) {
                dy = -2 / (eps + x * x);
                dp = -4 * x / (eps + x * x);
              }),
          [=](double x) { return 1 / (eps + x * x); },
          [=](double x) { return -2 * x / ((eps + x * x) * (eps + x * x)); },
          linear_guess(-1, 1, yb, yb)};
}

// ln cosh without overflow.
inline double log_cosh(double z) {
  const double a = std::abs(z);
  return a + std::log1p(std::exp(-2 * a)) - std::numbers::ln2;
}

// T20: εy'' + (y')² = 1 on [0, 1] (a corner layer at x = 0.745).
inline StandardProblem t20(double eps) {
  const double ya = 1 + eps * log_cosh(0.745 / eps), yb = 1 + eps * log_cosh(0.255 / eps);
  return {"T20",
          second_order(
              0, 1, ya, yb, [eps](double, double, double p) { return (1 - p * p) / eps; },
              [eps](double, double, double p, double& dy, double& dp) {
                dy = 0.0;
                dp = -2 * p / eps;
              }),
          [=](double x) { return 1 + eps * log_cosh((x - 0.745) / eps); },
          [=](double x) { return std::tanh((x - 0.745) / eps); }, linear_guess(0, 1, ya, yb)};
}

// T21: εy'' = y + y² − exp(−2x/√ε) on [0, 1], y = exp(−x/√ε).
inline StandardProblem t21(double eps) {
  const double r = 1 / std::sqrt(eps);
  return {
      "T21",
      second_order(
          0, 1, 1, std::exp(-r),
          [eps, r](double x, double y, double) { return (y + y * y - std::exp(-2 * x * r)) / eps; },
          [eps](double, double y, double, double& dy, double& dp) {
            dy = (1 + 2 * y) / eps;
            dp = 0.0;
          }),
      [=](double x) { return std::exp(-x * r); }, [=](double x) { return -r * std::exp(-x * r); },
      linear_guess(0, 1, 1, std::exp(-r))};
}

// Bratu: y'' + λ e^y = 0, y(0) = y(1) = 0; y = −2 ln[cosh((x − ½)θ/2)/cosh(θ/4)] with
// θ = √(2λ) cosh(θ/4): two solutions for λ < λc = 3.513830719125161.
inline StandardProblem bratu(double lambda, double theta, double guess_amplitude) {
  return {"Bratu",
          second_order(
              0, 1, 0, 0, [lambda](double, double y, double) { return -lambda * std::exp(y); },
              [lambda](double, double y, double, double& dy, double& dp) {
                dy = -lambda * std::exp(y);
                dp = 0.0;
              }),
          [=](double x) {
            return -2 * std::log(std::cosh((x - 0.5) * theta / 2) / std::cosh(theta / 4));
          },
          [=](double x) { return -theta * std::tanh((x - 0.5) * theta / 2); },
          [=](double x, std::span<double> y) {
            y[0] = guess_amplitude * std::sin(std::numbers::pi * x);
            y[1] = guess_amplitude * std::numbers::pi * std::cos(std::numbers::pi * x);
          }};
}

// Troesch: y'' = μ sinh(μy), y(0) = 0, y(1) = 1. No closed form; y'(0) is known.
inline StandardProblem troesch(double mu) {
  return {"Troesch",
          second_order(
              0, 1, 0, 1, [mu](double, double y, double) { return mu * std::sinh(mu * y); },
              [mu](double, double y, double, double& dy, double& dp) {
                dy = mu * mu * std::cosh(mu * y);
                dp = 0.0;
              }),
          nullptr, nullptr, linear_guess(0, 1, 0, 1)};
}

}  // namespace knudsen::testing
