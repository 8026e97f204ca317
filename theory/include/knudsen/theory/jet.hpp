#pragma once
// A second-order jet: the value of a function of one variable (here the solids fraction ν) with its
// first and second derivatives, carried through arithmetic by the chain rule. The closures are
// written once, in the paper's form, on this type; their ν-derivatives are then exact (to
// round-off) rather than finite differences, and cannot drift from the formula they differentiate.

#include <cmath>
#include <limits>

namespace knudsen::theory {

struct Jet {
  double value = 0.0;
  double d1 = 0.0;  // d/dν
  double d2 = 0.0;  // d²/dν²

  constexpr Jet() = default;
  constexpr Jet(double v) : value(v) {}  // NOLINT: a constant is a jet with zero derivatives
  constexpr Jet(double v, double first, double second) : value(v), d1(first), d2(second) {}

  // The independent variable itself: dν/dν = 1.
  static constexpr Jet variable(double v) { return {v, 1.0, 0.0}; }
};

constexpr Jet operator-(const Jet& a) {
  return {-a.value, -a.d1, -a.d2};
}
constexpr Jet operator+(const Jet& a, const Jet& b) {
  return {a.value + b.value, a.d1 + b.d1, a.d2 + b.d2};
}
constexpr Jet operator-(const Jet& a, const Jet& b) {
  return {a.value - b.value, a.d1 - b.d1, a.d2 - b.d2};
}
constexpr Jet operator*(const Jet& a, const Jet& b) {
  return {a.value * b.value, a.d1 * b.value + a.value * b.d1,
          a.d2 * b.value + 2.0 * a.d1 * b.d1 + a.value * b.d2};
}
constexpr Jet reciprocal(const Jet& b) {
  const double r = 1.0 / b.value;
  // (1/b)' = -b'/b², (1/b)'' = 2b'²/b³ - b''/b²
  return {r, -b.d1 * r * r, (2.0 * b.d1 * b.d1 * r - b.d2) * r * r};
}
// Quotients divide the values (rather than multiply by a reciprocal) so that a formula gives the
// same value on doubles, first-order and second-order jets, to the last bit.
constexpr Jet operator/(const Jet& a, const Jet& b) {
  const double q = a.value / b.value;
  const double q1 = (a.d1 - q * b.d1) / b.value;
  return {q, q1, (a.d2 - 2.0 * q1 * b.d1 - q * b.d2) / b.value};
}
constexpr Jet operator*(double s, const Jet& a) {
  return {s * a.value, s * a.d1, s * a.d2};
}
constexpr Jet operator*(const Jet& a, double s) {
  return s * a;
}
constexpr Jet operator/(const Jet& a, double s) {
  return {a.value / s, a.d1 / s, a.d2 / s};
}
constexpr Jet operator+(const Jet& a, double s) {
  return {a.value + s, a.d1, a.d2};
}
constexpr Jet operator+(double s, const Jet& a) {
  return a + s;
}
constexpr Jet operator-(const Jet& a, double s) {
  return {a.value - s, a.d1, a.d2};
}
constexpr Jet operator-(double s, const Jet& a) {
  return {s - a.value, -a.d1, -a.d2};
}
constexpr Jet operator/(double s, const Jet& a) {
  const double q = s / a.value;
  const double q1 = -q * a.d1 / a.value;
  return {q, q1, (-2.0 * q1 * a.d1 - q * a.d2) / a.value};
}

// f(a) for a scalar function whose value and first two derivatives at a.value are f0, f1, f2.
constexpr Jet compose(const Jet& a, double f0, double f1, double f2) {
  return {f0, f1 * a.d1, f2 * a.d1 * a.d1 + f1 * a.d2};
}

inline Jet pow(const Jet& a, double p) {
  const double f0 = std::pow(a.value, p);
  return compose(a, f0, p * f0 / a.value, p * (p - 1.0) * f0 / (a.value * a.value));
}

// A first-order jet: value and d/dν only. What the Jacobian of the conduction equations needs of
// K, M and γ (only the pressure's second derivatives enter it), at about half the arithmetic.
struct Jet1 {
  double value = 0.0;
  double d1 = 0.0;

  constexpr Jet1() = default;
  constexpr Jet1(double v) : value(v) {}  // NOLINT: a constant is a jet with zero derivative
  constexpr Jet1(double v, double first) : value(v), d1(first) {}

  static constexpr Jet1 variable(double v) { return {v, 1.0}; }
  // As a second-order jet whose second derivative was not computed (NaN, so that a use shows).
  Jet widened() const { return {value, d1, std::numeric_limits<double>::quiet_NaN()}; }
};

constexpr Jet1 operator-(const Jet1& a) {
  return {-a.value, -a.d1};
}
constexpr Jet1 operator+(const Jet1& a, const Jet1& b) {
  return {a.value + b.value, a.d1 + b.d1};
}
constexpr Jet1 operator-(const Jet1& a, const Jet1& b) {
  return {a.value - b.value, a.d1 - b.d1};
}
constexpr Jet1 operator*(const Jet1& a, const Jet1& b) {
  return {a.value * b.value, a.d1 * b.value + a.value * b.d1};
}
constexpr Jet1 reciprocal(const Jet1& b) {
  const double r = 1.0 / b.value;
  return {r, -b.d1 * r * r};
}
constexpr Jet1 operator/(const Jet1& a, const Jet1& b) {
  const double q = a.value / b.value;
  return {q, (a.d1 - q * b.d1) / b.value};
}
constexpr Jet1 operator*(double s, const Jet1& a) {
  return {s * a.value, s * a.d1};
}
constexpr Jet1 operator*(const Jet1& a, double s) {
  return s * a;
}
constexpr Jet1 operator/(const Jet1& a, double s) {
  return {a.value / s, a.d1 / s};
}
constexpr Jet1 operator+(const Jet1& a, double s) {
  return {a.value + s, a.d1};
}
constexpr Jet1 operator+(double s, const Jet1& a) {
  return a + s;
}
constexpr Jet1 operator-(const Jet1& a, double s) {
  return {a.value - s, a.d1};
}
constexpr Jet1 operator-(double s, const Jet1& a) {
  return {s - a.value, -a.d1};
}
constexpr Jet1 operator/(double s, const Jet1& a) {
  const double q = s / a.value;
  return {q, -q * a.d1 / a.value};
}

}  // namespace knudsen::theory
