// knudsen.closure: a closure's coefficients and their partial derivatives, broadcast over numpy
// arrays of ν and T (theory/closure.hpp: Closure::evaluate, one call per element).

#include <cmath>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "convert.hpp"
#include "knudsen/common/error.hpp"
#include "knudsen/theory/closure.hpp"

namespace knudsen::python {

namespace {

struct PyClosure {
  std::shared_ptr<const theory::Closure> closure;
  double L_over_d;
  std::string g0;

  // The coefficients at one (ν, T), after the checks the closure's domain needs.
  theory::Coefficients at(double nu, double T) const {
    const double pole = closure->radial_distribution().pole();
    if (!(nu > 0.0 && nu < pole)) {
      throw InputError(
          fmt::format("nu = {} is outside (0, {}), where g0 {} is defined", nu, pole, g0));
    }
    if (!(T > 0.0) || !std::isfinite(T)) {
      throw InputError(fmt::format("T = {} must be positive (in units of T_C)", T));
    }
    return closure->evaluate(nu, T);
  }
};

using Array = py::array_t<double, py::array::forcecast>;

// numpy's ValueError for shapes that do not broadcast (pybind11's vectorize would raise a
// RuntimeError).
template <class... Objects>
void check_shapes(const Objects&... arrays) {
  if ((py::isinstance<py::array>(arrays) || ...) || (py::isinstance<py::list>(arrays) || ...)) {
    py::module_::import("numpy").attr("broadcast")(arrays...);
  }
}

// f(ν, T) over numpy's broadcast of nu and T: a float for two scalars, an array otherwise.
template <class F>
py::object broadcast(const F& f, const py::object& nu, const py::object& T) {
  check_shapes(nu, T);
  return py::vectorize([&f](double n, double t) { return f(n, t); })(Array::ensure(nu),
                                                                     Array::ensure(T));
}

// A coefficient or one of its partial derivatives, chosen by name.
py::object partials(const PyClosure& c, const py::object& nu, const py::object& T,
                    const std::optional<std::string>& derivative,
                    theory::Partials theory::Coefficients::*which, const char* what) {
  const std::string d = derivative.value_or("");
  if (d.empty())
    return broadcast([&](double n, double t) { return (c.at(n, t).*which).value; }, nu, T);
  if (d == "nu")
    return broadcast([&](double n, double t) { return (c.at(n, t).*which).d_nu; }, nu, T);
  if (d == "T")
    return broadcast([&](double n, double t) { return (c.at(n, t).*which).d_T; }, nu, T);
  throw InputError(fmt::format("{}: derivative must be None, 'nu' or 'T', got '{}'", what, d));
}

py::object pressure(const PyClosure& c, const py::object& nu, const py::object& T,
                    const std::optional<std::string>& derivative) {
  using P = theory::PressurePartials;
  const std::string d = derivative.value_or("");
  double P::*member = nullptr;
  if (d.empty()) member = &P::value;
  if (d == "nu") member = &P::d_nu;
  if (d == "T") member = &P::d_T;
  if (d == "nu_nu") member = &P::d_nu_nu;
  if (d == "nu_T") member = &P::d_nu_T;
  if (d == "T_T") member = &P::d_T_T;
  if (!member) {
    throw InputError(fmt::format(
        "pressure: derivative must be None, 'nu', 'T', 'nu_nu', 'nu_T' or 'T_T', got '{}'", d));
  }
  return broadcast([&](double n, double t) { return c.at(n, t).pressure.*member; }, nu, T);
}

}  // namespace

void add_closure(py::module_& m) {
  py::class_<PyClosure>(m, "Closure",
                        R"(A Navier–Stokes-order closure (paper Section 3) at one e and L/d.

Made by knudsen.closure(theory, e, L_over_d, g0). Every method takes nu (the solids fraction) and T
(the granular temperature, in units of T_C) as numbers or numpy arrays, broadcast against each
other as numpy does, and returns a float or an array. Units are the paper's: m = 1, lengths in
units of L (d = 1/(L/d)), n = 6 nu/(pi d^3). derivative=None gives the coefficient itself,
'nu' its partial derivative at constant T, 'T' at constant nu (the pressure also 'nu_nu', 'nu_T',
'T_T'). The values are exactly those of the C++ library's Closure::evaluate.)")
      .def_property_readonly(
          "theory", [](const PyClosure& c) { return std::string(c.closure->name()); },
          "The closure's name: 'jenkins' (eq 7) or 'garzo-dufty' (eq 8).")
      .def_property_readonly(
          "e", [](const PyClosure& c) { return c.closure->restitution(); },
          "The coefficient of restitution.")
      .def_property_readonly(
          "L_over_d", [](const PyClosure& c) { return c.L_over_d; },
          "L/d, the domain width over the particle diameter.")
      .def_property_readonly(
          "d", [](const PyClosure& c) { return c.closure->diameter(); },
          "The particle diameter in units of L, 1/(L/d).")
      .def_property_readonly(
          "g0", [](const PyClosure& c) { return c.g0; },
          "The radial distribution at contact (eq 16 for carnahan-starling).")
      .def_property_readonly(
          "pole", [](const PyClosure& c) { return c.closure->radial_distribution().pole(); },
          "The solids fraction where g0 diverges (1 for carnahan-starling, 0.64 for the dense "
          "branches): the closure is defined for 0 < nu < pole.")
      .def(
          "conductivity",
          [](const PyClosure& c, const py::object& nu, const py::object& T,
             const std::optional<std::string>& derivative) {
            return partials(c, nu, T, derivative, &theory::Coefficients::conductivity,
                            "conductivity");
          },
          py::arg("nu"), py::arg("T"), py::arg("derivative") = py::none(),
          "K, the coefficient of -dT/dx in the heat flux q = -K dT/dx - M dn/dx (eqs 7, 8), in "
          "units of T_C^(1/2)/L^2 (m = 1; q in T_C^(3/2)/L^3).")
      .def(
          "dn_coefficient",
          [](const PyClosure& c, const py::object& nu, const py::object& T,
             const std::optional<std::string>& derivative) {
            return partials(c, nu, T, derivative, &theory::Coefficients::dn_coefficient,
                            "dn_coefficient");
          },
          py::arg("nu"), py::arg("T"), py::arg("derivative") = py::none(),
          "M, the coefficient of -dn/dx in the heat flux (eq 8; zero for Jenkins), in units of "
          "T_C^(3/2) L (m = 1), with n = 6 nu/(pi d^3) the number density in units of 1/L^3.")
      .def("pressure", &pressure, py::arg("nu"), py::arg("T"), py::arg("derivative") = py::none(),
           "P, the pressure (eqs 19, 21), in units of T_C/L^3 (m = 1).")
      .def(
          "dissipation",
          [](const PyClosure& c, const py::object& nu, const py::object& T,
             const std::optional<std::string>& derivative) {
            return partials(c, nu, T, derivative, &theory::Coefficients::dissipation,
                            "dissipation");
          },
          py::arg("nu"), py::arg("T"), py::arg("derivative") = py::none(),
          "gamma, the dissipation rate of granular energy per unit volume (eqs 20, 22), in units "
          "of T_C^(3/2)/L^4 (m = 1).")
      .def(
          "heat_flux",
          [](const PyClosure& c, const py::object& nu, const py::object& T,
             const py::object& dnu_dx, const py::object& dT_dx) {
            check_shapes(nu, T, dnu_dx, dT_dx);
            return py::vectorize([&c](double n, double t, double dn, double dt) {
              c.at(n, t);  // the domain checks
              return c.closure->heat_flux(n, t, dn, dt);
            })(Array::ensure(nu), Array::ensure(T), Array::ensure(dnu_dx), Array::ensure(dT_dx));
          },
          py::arg("nu"), py::arg("T"), py::arg("dnu_dx"), py::arg("dT_dx"),
          "q = -K dT/dx - M dn/dx (eqs 7, 8) at nu, T with the gradients dnu/dx and dT/dx (x in "
          "units of L), broadcast; in units of T_C^(3/2)/L^3 (m = 1).")
      .def(
          "number_density",
          [](const PyClosure& c, const py::object& nu) {
            return py::vectorize([&c](double n) { return c.closure->number_density(n); })(
                Array::ensure(nu));
          },
          py::arg("nu"), "n = 6 nu/(pi d^3), in units of 1/L^3.")
      .def(
          "evaluate",
          [](const PyClosure& c, const py::object& nu, const py::object& T) {
            py::dict all;
            for (const char* d : {"", "nu", "T"}) {
              const auto name = [&](const char* base) {
                return std::string(base) + (*d ? std::string("_d_") + d : std::string());
              };
              const std::optional<std::string> which =
                  *d ? std::optional<std::string>(d) : std::nullopt;
              all[py::str(name("conductivity"))] =
                  partials(c, nu, T, which, &theory::Coefficients::conductivity, "conductivity");
              all[py::str(name("dn_coefficient"))] = partials(
                  c, nu, T, which, &theory::Coefficients::dn_coefficient, "dn_coefficient");
              all[py::str(name("pressure"))] = pressure(c, nu, T, which);
              all[py::str(name("dissipation"))] =
                  partials(c, nu, T, which, &theory::Coefficients::dissipation, "dissipation");
            }
            for (const char* d : {"nu_nu", "nu_T", "T_T"}) {
              all[py::str(std::string("pressure_d_") + d)] = pressure(c, nu, T, std::string(d));
            }
            return all;
          },
          py::arg("nu"), py::arg("T"),
          "Every coefficient and partial derivative at once, as a dict: conductivity, "
          "conductivity_d_nu, conductivity_d_T, the same for dn_coefficient, pressure and "
          "dissipation, and pressure_d_nu_nu, pressure_d_nu_T, pressure_d_T_T.")
      .def("__repr__", [](const PyClosure& c) {
        return fmt::format("knudsen.closure('{}', e={}, L_over_d={}, g0='{}')", c.closure->name(),
                           c.closure->restitution(), c.L_over_d, c.g0);
      });

  m.def(
      "closure",
      [](const std::string& theory, double e, double L_over_d, const std::string& g0) {
        if (!(L_over_d > 1.0) || !std::isfinite(L_over_d)) {
          throw InputError(fmt::format("--L-over-d must be greater than 1, got {}", L_over_d));
        }
        PyClosure c;
        c.closure = theory::make_closure(
            theory, {.restitution = e, .diameter = 1.0 / L_over_d, .radial_distribution = g0});
        c.L_over_d = L_over_d;
        c.g0 = g0;
        return c;
      },
      py::arg("theory"), py::arg("e"), py::arg("L_over_d"), py::arg("g0") = "carnahan-starling",
      R"(A closure: theory 'jenkins' (eq 7) or 'garzo-dufty' (eq 8), at restitution e in (0, 1] and
L/d > 1, with the radial distribution g0 at contact ('carnahan-starling', eq 16; 'lun-savage' or
'torquato', which diverge at random close packing, 0.64).

>>> k = knudsen.closure("garzo-dufty", e=0.9, L_over_d=35)
>>> k.conductivity(0.15, 1.0), k.pressure([0.05, 0.1], 1.0, derivative="nu")

ValueError (knudsen.InputError) names a bad parameter.)");
}

}  // namespace knudsen::python
