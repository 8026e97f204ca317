#include "knudsen/theory/closure.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "knudsen/common/error.hpp"

namespace knudsen::theory {

ClosureRegistry& closure_registry() {
  static ClosureRegistry registry("theory");
  return registry;
}

std::unique_ptr<Closure> make_closure(std::string_view theory, const ClosureSettings& settings) {
  return closure_registry().create(theory, settings);
}

std::vector<std::string> closure_names() {
  return closure_registry().names();
}

Closure::Closure(const ClosureSettings& settings)
    : restitution_(settings.restitution), diameter_(settings.diameter) {
  if (!(restitution_ > 0.0 && restitution_ <= 1.0)) {
    throw InputError(
        fmt::format("e (coefficient of restitution) must be in (0, 1], got {}", restitution_));
  }
  if (!(diameter_ > 0.0 && std::isfinite(diameter_))) {
    throw InputError(fmt::format("d = 1/(L/d) must be positive and finite, got {}", diameter_));
  }
  g0_ = make_radial_distribution(settings.radial_distribution);
}

double Closure::number_density(double nu) const {
  return 6.0 * nu / (std::numbers::pi * diameter_ * diameter_ * diameter_);
}

double Closure::heat_flux(double nu, double T, double dnu_dx, double dT_dx) const {
  const Coefficients c = evaluate(nu, T);
  const double dn_dx = number_density(dnu_dx);  // n is linear in ν
  return -c.conductivity.value * dT_dx - c.dn_coefficient.value * dn_dx;
}

Coefficients Closure::scaled(const Reduced& r, double d, double T) {
  const double sqrt_T = std::sqrt(T);
  const double k_scale = sqrt_T / (d * d);              // K = √T/d² k(ν)
  const double m_scale = d * T * sqrt_T;                // M = d T^{3/2} μ(ν)
  const double p_scale = T / (d * d * d);               // P = T/d³ p(ν)
  const double g_scale = T * sqrt_T / (d * d * d * d);  // γ = T^{3/2}/d⁴ Γ(ν)

  // A coefficient c(ν) T^a: ∂/∂T = a c / T.
  const auto partials = [T](const Jet& f, double scale, double power) {
    const double value = scale * f.value;
    return Partials{value, scale * f.d1, power * value / T};
  };
  Coefficients c;
  c.conductivity = partials(r.conductivity, k_scale, 0.5);
  c.dn_coefficient = partials(r.dn_coefficient, m_scale, 1.5);
  c.dissipation = partials(r.dissipation, g_scale, 1.5);
  c.pressure = {p_scale * r.pressure.value,     p_scale * r.pressure.d1,
                p_scale * r.pressure.value / T, p_scale * r.pressure.d2,
                p_scale * r.pressure.d1 / T,    0.0};
  return c;
}

Coefficients Closure::evaluate(double nu, double T) const {
  return scaled(reduced_to_first_order(nu), diameter_, T);
}

Coefficients Closure::values(double nu, double T) const {
  return scaled(reduced_values(nu), diameter_, T);
}

}  // namespace knudsen::theory
