#pragma once
// Compile-time sizes for the small per-interval kernels (as condensation.hpp does for the stage
// condensation): a kernel written once over size types that are either std::integral_constant
// (its short loops unroll) or plain ints runs with constants for the common sizes and with
// run-time values otherwise, the same arithmetic in the same order either way.

#include <type_traits>

namespace knudsen::bvp::detail {

template <int V>
using Count = std::integral_constant<int, V>;

// Calls f(n, s) with n components and s stages as compile-time constants for 4 components at
// 3, 4, 5 or 6 stages (orders 4, 6, 8 and 10 of a four-component problem such as the conduction
// problem), and as ints otherwise.
template <class F>
decltype(auto) with_sizes(int n, int s, F&& f) {
  if (n == 4 && s == 3) return f(Count<4>{}, Count<3>{});
  if (n == 4 && s == 4) return f(Count<4>{}, Count<4>{});
  if (n == 4 && s == 5) return f(Count<4>{}, Count<5>{});
  if (n == 4 && s == 6) return f(Count<4>{}, Count<6>{});
  return f(n, s);
}

}  // namespace knudsen::bvp::detail
