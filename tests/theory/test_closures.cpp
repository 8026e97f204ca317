#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>

#include <doctest/doctest.h>

#include "finite_difference.hpp"
#include "knudsen/common/error.hpp"
#include "knudsen/theory/closure.hpp"
#include "knudsen/theory/garzo_dufty.hpp"

using namespace knudsen::theory;
using knudsen::testing::central_difference;

namespace {

constexpr double pi = std::numbers::pi;

std::unique_ptr<Closure> closure(const std::string& name, double e, double L_over_d = 35.0,
                                 const std::string& g0 = "carnahan-starling") {
  return make_closure(name,
                      {.restitution = e, .diameter = 1.0 / L_over_d, .radial_distribution = g0});
}

bool close(double a, double b, double relative) {
  return std::abs(a - b) <= relative * std::max(std::abs(a), std::abs(b));
}

}  // namespace

TEST_CASE("the two theories are registered by name; a typo lists the valid names") {
  const auto names = closure_names();
  CHECK(names == std::vector<std::string>{"garzo-dufty", "jenkins"});
  try {
    closure("jenkns", 1.0);
    FAIL("no error");
  } catch (const knudsen::InputError& error) {
    const std::string message = error.what();
    CHECK(message.find("unknown theory 'jenkns'") != std::string::npos);
    CHECK(message.find("garzo-dufty, jenkins") != std::string::npos);
    CHECK(message.find("did you mean 'jenkins'") != std::string::npos);
  }
  CHECK_THROWS_AS(closure("jenkins", 1.5), knudsen::InputError);
  CHECK_THROWS_AS(closure("jenkins", 0.0), knudsen::InputError);
  CHECK_THROWS_AS(closure("garzo-dufty", std::nan("")), knudsen::InputError);
  CHECK_THROWS_WITH_AS(closure("jenkins", 0.9, 35, "cs"), doctest::Contains("carnahan-starling"),
                       knudsen::InputError);
}

TEST_CASE("Jenkins at a hand-computed point: nu = 0.1, T = 2, L/d = 35, e = 0.9") {
  const auto jenkins = closure("jenkins", 0.9);
  const Coefficients c = jenkins->evaluate(0.1, 2.0);
  // g0 = 950/729 = 1.3031550068587...
  // eq 7 bracket: 1/g0 + (24/5)ν + (144/25)(1 + 32/(9π)) ν² g0
  //             = 0.7673684210526 + 0.48 + 5.76 · 2.1317684841 · 0.01 · 1.3031550069
  //             = 0.7673684210526 + 0.48 + 0.1600142269629 = 1.4073826480155
  // K = (75/64)/√π · √T/d² · bracket = 0.66115966822 · 1.41421356237 · 1225 · 1.4073826480155
  //   = 1612.01705313507
  CHECK(c.conductivity.value == doctest::Approx(1612.01705313507).epsilon(1e-12));
  CHECK(c.dn_coefficient.value == 0.0);
  // eq 19: P = 6ν/(π d³) T (1 + 4ν g0) = 0.1909859317 · 42875 · 2 · (1 + 0.4 · 1.3031550069)
  //          = 8188.521822078 · 2 · 1.5212620027 = 24913.7742131263
  CHECK(c.pressure.value == doctest::Approx(24913.7742131263).epsilon(1e-12));
  // eq 20: γ = 24ν g0/(d√π) (1 − e) n T^{3/2}, n = 6ν/(π d³) = 8188.521822078
  //          = 24 · 0.1 · 1.3031550069 · 35/1.7724538509 · 0.1 · 8188.521822078 · 2^{3/2}
  //          = 143037.835935019
  CHECK(c.dissipation.value == doctest::Approx(143037.835935019).epsilon(1e-12));
}

TEST_CASE("Garzo-Dufty reduced quantities at a hand-computed point: nu = 0.1, e = 0.9") {
  using namespace garzo_dufty;
  const double e = 0.9, nu = 0.1, g0 = 950.0 / 729.0;
  const double dg0 = 4.8 / 1.3122;  // (5 − 2ν)/(2(1 − ν)⁴)
  // eq 13: c* = 32 · 0.1 · (1 − 1.62)/(81 − 15.3 + 30 · 0.81 · 0.1) = −1.984/68.13
  CHECK(c_star(e) == doctest::Approx(-1.984 / 68.13).epsilon(1e-14));
  // c* = 2 a₂ with a₂ = −0.01456 (e = 0.9), −0.01258 (0.8), +0.05246 (0.5): van Noije & Ernst 1998
  CHECK(c_star(0.9) / 2 == doctest::Approx(-0.01456).epsilon(3e-4));
  CHECK(c_star(0.8) / 2 == doctest::Approx(-0.01258).epsilon(3e-4));
  CHECK(c_star(0.5) / 2 == doctest::Approx(0.05246).epsilon(3e-4));
  CHECK(c_star(1.0) == 0.0);
  CHECK(std::abs(c_star(1.0 / std::sqrt(2.0))) < 1e-15);  // changes sign at e = 1/√2
  // eq 11: ζ* = (5/12) g0 (1 − 0.81)(1 + (3/32) c*) = 0.0791666667 · 1.3031550069 · 0.9972699252
  CHECK(zeta_star(e, g0) == doctest::Approx(0.10288478594440503).epsilon(1e-13));
  // eq 10: ν_κ* = (1/3) · 1.9 · g0 · (1 + (33/16) · 0.1 + (16.3/1024) c*) = 0.9951735496809
  CHECK(nu_kappa_star(e, g0) == doctest::Approx(0.9951735496808696).epsilon(1e-13));
  // eq 12: p* = 1 + 2 · 0.1 · 1.9 · g0 = 1.4951989026063
  CHECK(p_star(e, nu, g0) == doctest::Approx(1.49519890260631).epsilon(1e-14));
  // eq 9: κ_k* = (2/3)/(ν_κ* − 2ζ*) [1 + (1/2)(1 + p*)c* + (3/5)ν g0 (1.9)² {0.8 + (0.95 −
  // 5/5.7)c*}]
  //            = 1.0040327356323
  CHECK(kappa_k_star(e, nu, g0) == doctest::Approx(1.0040327356322956).epsilon(1e-13));
  // eqs 14–15 with ν g0′/g0 = 0.2807017544 and ν p*′/p* = 0.4241590214: μ_k* = 0.1113610470313
  CHECK(mu_k_star(e, nu, g0, dg0) == doctest::Approx(0.11136104703130316).epsilon(1e-13));

  const auto gd = closure("garzo-dufty", e);
  const Coefficients c = gd->evaluate(nu, 2.0);
  // eq 8: K = (75/64)/√π · √2 · 35² · [κ_k*(1 + (6/5)ν g0 · 1.9) + (256/(25π)) ν² g0 · 1.9 (1 +
  // 7c*/32)]
  CHECK(c.conductivity.value == doctest::Approx(1583.5634701954698).epsilon(1e-12));
  // eq 8: M = (25/128) d √π T^{3/2}/ν · μ_k* (1 + (6/5)ν g0 · 1.9)
  CHECK(c.dn_coefficient.value == doctest::Approx(0.040410587587222144).epsilon(1e-12));
}

TEST_CASE("homogeneous cooling per collision from c*: (1-e^2)/3 (1 + 3a2/16)/(1 - a2/16)") {
  // physics-and-checks.md: 0.06310 (e = 0.9), 0.11962 (0.8), 0.25329 (0.5), a₂ = c*/2.
  const auto rate = [](double e) {
    const double a2 = garzo_dufty::c_star(e) / 2;
    return (1 - e * e) / 3 * (1 + 3 * a2 / 16) / (1 - a2 / 16);
  };
  CHECK(rate(0.9) == doctest::Approx(0.06310).epsilon(1e-4));
  CHECK(rate(0.8) == doctest::Approx(0.11962).epsilon(1e-4));
  CHECK(rate(0.5) == doctest::Approx(0.25329).epsilon(1e-4));
}

TEST_CASE("at e = 1 Garzo-Dufty equals Jenkins equals Enskog to round-off") {
  for (const char* g0 : {"carnahan-starling", "lun-savage"}) {
    const auto jenkins = closure("jenkins", 1.0, 35, g0);
    const auto gd = closure("garzo-dufty", 1.0, 35, g0);
    for (double nu : {1e-4, 0.01, 0.05, 0.15, 0.3, 0.5, 0.6}) {
      for (double T : {0.01, 1.0, 100.0}) {
        CAPTURE(g0);
        CAPTURE(nu);
        CAPTURE(T);
        const Coefficients j = jenkins->evaluate(nu, T);
        const Coefficients g = gd->evaluate(nu, T);
        CHECK(close(g.conductivity.value, j.conductivity.value, 1e-14));
        CHECK(close(g.conductivity.d_nu, j.conductivity.d_nu, 1e-13));
        CHECK(close(g.pressure.value, j.pressure.value, 1e-14));
        CHECK(close(g.pressure.d_nu, j.pressure.d_nu, 1e-14));
        CHECK(g.dn_coefficient.value == 0.0);
        CHECK(g.dn_coefficient.d_nu == 0.0);
        CHECK(g.dissipation.value == 0.0);
        CHECK(j.dissipation.value == 0.0);
        // Enskog: K = κ0 [(1 + 12νg0/5)²/g0 + 512ν²g0/(25π)], κ0 = (75/64)√(T/π)/d²
        const double g0v = jenkins->radial_distribution().g0(nu);
        const double d = jenkins->diameter();
        const double enskog =
            75.0 / 64.0 * std::sqrt(T / pi) / (d * d) *
            (std::pow(1 + 12 * nu * g0v / 5, 2) / g0v + 512 * nu * nu * g0v / (25 * pi));
        CHECK(close(j.conductivity.value, enskog, 1e-14));
      }
    }
  }
}

TEST_CASE("every partial derivative agrees with a central difference") {
  using Getter = std::function<double(const Coefficients&)>;
  struct Check {
    const char* what;
    Getter value;
    Getter d_nu;
    Getter d_T;
  };
  const std::vector<Check> checks = {
      {"K", [](auto& c) { return c.conductivity.value; },
       [](auto& c) { return c.conductivity.d_nu; }, [](auto& c) { return c.conductivity.d_T; }},
      {"M", [](auto& c) { return c.dn_coefficient.value; },
       [](auto& c) { return c.dn_coefficient.d_nu; }, [](auto& c) { return c.dn_coefficient.d_T; }},
      {"gamma", [](auto& c) { return c.dissipation.value; },
       [](auto& c) { return c.dissipation.d_nu; }, [](auto& c) { return c.dissipation.d_T; }},
      {"P", [](auto& c) { return c.pressure.value; }, [](auto& c) { return c.pressure.d_nu; },
       [](auto& c) { return c.pressure.d_T; }},
      {"dP/dnu", [](auto& c) { return c.pressure.d_nu; },
       [](auto& c) { return c.pressure.d_nu_nu; }, [](auto& c) { return c.pressure.d_nu_T; }},
      {"dP/dT", [](auto& c) { return c.pressure.d_T; }, [](auto& c) { return c.pressure.d_nu_T; },
       [](auto& c) { return c.pressure.d_T_T; }},
  };
  int compared = 0;
  for (const auto& theory : closure_names()) {
    for (const char* g0 : {"carnahan-starling", "lun-savage", "torquato"}) {
      for (double e : {0.3, 0.5, 0.7, 0.9, 0.99, 1.0}) {
        const auto model = closure(theory, e, 35, g0);
        for (double nu : {1e-4, 1e-3, 0.01, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6}) {
          for (double T : {0.01, 0.3, 1.0, 10.0, 100.0}) {
            const double h_nu = 1e-3 * std::min(nu, 0.64 - nu);
            const double h_T = 1e-3 * T;
            const Coefficients c = model->evaluate(nu, T);
            for (const auto& check : checks) {
              CAPTURE(theory);
              CAPTURE(g0);
              CAPTURE(e);
              CAPTURE(nu);
              CAPTURE(T);
              CAPTURE(check.what);
              const auto in_nu = central_difference(
                  [&](double x) { return check.value(model->evaluate(x, T)); }, nu, h_nu);
              const auto in_T = central_difference(
                  [&](double x) { return check.value(model->evaluate(nu, x)); }, T, h_T);
              CHECK(std::abs(check.d_nu(c) - in_nu.value) <= in_nu.tolerance);
              CHECK(std::abs(check.d_T(c) - in_T.value) <= in_T.tolerance);
              compared += 2;
            }
          }
        }
      }
    }
  }
  CHECK(compared == 2 * 3 * 6 * 10 * 5 * 6 * 2);
}

TEST_CASE("values() is evaluate() without the derivatives a right-hand side does not need") {
  // Same arithmetic for what it returns, so a collocation residual and its Jacobian agree exactly.
  for (const auto& theory : closure_names()) {
    for (const char* g0 : {"carnahan-starling", "lun-savage", "torquato"}) {
      const auto model = closure(theory, 0.8, 35, g0);
      for (double nu : {1e-4, 0.05, 0.3, 0.55}) {
        for (double T : {0.01, 1.0, 100.0}) {
          CAPTURE(theory);
          CAPTURE(g0);
          CAPTURE(nu);
          CAPTURE(T);
          const Coefficients full = model->evaluate(nu, T), values = model->values(nu, T);
          CHECK(values.conductivity.value == full.conductivity.value);
          CHECK(values.dn_coefficient.value == full.dn_coefficient.value);
          CHECK(values.dissipation.value == full.dissipation.value);
          CHECK(values.pressure.value == full.pressure.value);
          CHECK(values.pressure.d_nu == full.pressure.d_nu);
          CHECK(values.pressure.d_T == full.pressure.d_T);
        }
      }
    }
  }
}

TEST_CASE("the coefficients are smooth as e -> 1: no 0/0, no jump") {
  for (const auto& theory : closure_names()) {
    const auto elastic = closure(theory, 1.0);
    for (double nu : {1e-4, 0.05, 0.15, 0.4, 0.6}) {
      for (double T : {0.01, 1.0, 100.0}) {
        CAPTURE(theory);
        CAPTURE(nu);
        CAPTURE(T);
        const Coefficients at_one = elastic->evaluate(nu, T);
        // K and P change by O(1 − e): at 1 − e = 1e-12 by less than 1e-10 relative.
        const auto near = closure(theory, 1.0 - 1e-12);
        const Coefficients c = near->evaluate(nu, T);
        CHECK(close(c.conductivity.value, at_one.conductivity.value, 1e-10));
        CHECK(close(c.conductivity.d_nu, at_one.conductivity.d_nu, 1e-10));
        CHECK(close(c.pressure.value, at_one.pressure.value, 1e-10));
        // M and γ vanish at e = 1 and are linear in 1 − e near it: M/(1 − e) at 1 − e = 1e-12 and
        // 1e-9 agree to O(1e-9) (rounding of 1 − e itself is exact: Sterbenz).
        const auto farther = closure(theory, 1.0 - 1e-9);
        const Coefficients f = farther->evaluate(nu, T);
        const double delta_near = 1.0 - near->restitution();
        const double delta_far = 1.0 - farther->restitution();
        CHECK(std::isfinite(c.dn_coefficient.value));
        if (theory == "garzo-dufty") {
          CHECK(
              close(c.dn_coefficient.value / delta_near, f.dn_coefficient.value / delta_far, 1e-6));
          CHECK(c.dn_coefficient.value != 0.0);
        }
        CHECK(close(c.dissipation.value / delta_near, f.dissipation.value / delta_far, 1e-6));
        CHECK(c.dissipation.value > 0.0);
      }
    }
  }
}

TEST_CASE("heat flux q = -K dT/dx - M dn/dx with n = 6 nu/(pi d^3)") {
  const auto gd = closure("garzo-dufty", 0.8);
  const double nu = 0.12, T = 1.7, dnu = -0.3, dT = 0.9;
  const Coefficients c = gd->evaluate(nu, T);
  const double d = gd->diameter();
  const double fourier = -c.conductivity.value * dT;
  const double dn_term = -c.dn_coefficient.value * 6 * dnu / (pi * d * d * d);
  // the two terms partly cancel: allow a few roundings of the larger one
  const double rounding =
      8 * std::numeric_limits<double>::epsilon() * (std::abs(fourier) + std::abs(dn_term));
  CHECK(std::abs(gd->heat_flux(nu, T, dnu, dT) - (fourier + dn_term)) <= rounding);
  CHECK(std::abs(dn_term) > 0.01 * std::abs(fourier));  // the dn/dx term matters here
  CHECK(gd->number_density(nu) == doctest::Approx(6 * nu / (pi * d * d * d)).epsilon(1e-15));
  CHECK(gd->defined_at(0.99));
  CHECK_FALSE(gd->defined_at(1.0));
  CHECK_FALSE(closure("jenkins", 1.0, 35, "lun-savage")->defined_at(0.64));
}
