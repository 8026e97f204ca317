#pragma once
// Central differences with an error bound derived from the step, for checking exact derivatives.
//
// D(h) = (f(x+h) − f(x−h)) / 2h has truncation error c h² + O(h⁴), so the error of D(h/2) is
// estimated by |D(h) − D(h/2)| / 3 (Richardson). Rounding in f, relative ε per evaluation with up
// to ~50 roundings, adds at most 50 ε max|f| / h. The tolerance for an exact derivative is twice
// the sum: an error in the derivative larger than that cannot come from the difference quotient.

#include <algorithm>
#include <cmath>
#include <limits>

namespace knudsen::testing {

struct Difference {
  double value;      // D(h/2)
  double tolerance;  // bound on |D(h/2) − f'(x)|, doubled
};

template <class F>
Difference central_difference(F f, double x, double h) {
  constexpr double eps = std::numeric_limits<double>::epsilon();
  const double fp = f(x + h), fm = f(x - h), fp2 = f(x + h / 2), fm2 = f(x - h / 2);
  const double coarse = (fp - fm) / (2 * h);
  const double fine = (fp2 - fm2) / h;
  const double truncation = std::abs(coarse - fine) / 3.0;
  const double rounding =
      50.0 * eps * std::max({std::abs(fp), std::abs(fm), std::abs(fp2), std::abs(fm2)}) / (h / 2);
  return {fine, 2.0 * (truncation + rounding) + std::numeric_limits<double>::min()};
}

}  // namespace knudsen::testing
