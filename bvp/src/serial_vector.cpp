#include "serial_vector.hpp"

#include <cmath>

namespace knudsen::bvp::detail {

namespace {

using Index = sunindextype;

double* data(N_Vector v) {
  return NV_DATA_S(v);
}
Index length(N_Vector v) {
  return NV_LENGTH_S(v);
}

// z = a x + b y, with the library's special cases (each rounds differently from the general
// formula where it factors or drops a coefficient).
void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  const Index n = length(x);
  const double* xd = data(x);
  const double* yd = data(y);
  double* zd = data(z);
  const auto axpy = [n](double c, const double* from, double* to) {  // to += c from
    if (c == 1.0) {
      for (Index i = 0; i < n; ++i) to[i] += from[i];
    } else if (c == -1.0) {
      for (Index i = 0; i < n; ++i) to[i] -= from[i];
    } else {
      for (Index i = 0; i < n; ++i) to[i] += c * from[i];
    }
  };
  if (b == 1.0 && z == y) return axpy(a, xd, zd);
  if (a == 1.0 && z == x) return axpy(b, yd, zd);
  if (a == 1.0 && b == 1.0) {
    for (Index i = 0; i < n; ++i) zd[i] = xd[i] + yd[i];
    return;
  }
  if ((a == 1.0 && b == -1.0) || (a == -1.0 && b == 1.0)) {  // the positive one minus the other
    const double* plus = a == 1.0 ? xd : yd;
    const double* minus = a == 1.0 ? yd : xd;
    for (Index i = 0; i < n; ++i) zd[i] = plus[i] - minus[i];
    return;
  }
  if (a == 1.0 || b == 1.0) {  // c v + w, w the one with coefficient 1
    const double c = a == 1.0 ? b : a;
    const double* v = a == 1.0 ? yd : xd;
    const double* w = a == 1.0 ? xd : yd;
    for (Index i = 0; i < n; ++i) zd[i] = (c * v[i]) + w[i];
    return;
  }
  if (a == -1.0 || b == -1.0) {  // c v − w, w the one with coefficient −1
    const double c = a == -1.0 ? b : a;
    const double* v = a == -1.0 ? yd : xd;
    const double* w = a == -1.0 ? xd : yd;
    for (Index i = 0; i < n; ++i) zd[i] = (c * v[i]) - w[i];
    return;
  }
  if (a == b) {
    for (Index i = 0; i < n; ++i) zd[i] = a * (xd[i] + yd[i]);
    return;
  }
  if (a == -b) {
    for (Index i = 0; i < n; ++i) zd[i] = a * (xd[i] - yd[i]);
    return;
  }
  for (Index i = 0; i < n; ++i) zd[i] = (a * xd[i]) + (b * yd[i]);
}

void constant(sunrealtype c, N_Vector z) {
  const Index n = length(z);
  double* zd = data(z);
  for (Index i = 0; i < n; ++i) zd[i] = c;
}

void product(N_Vector x, N_Vector y, N_Vector z) {
  const Index n = length(x);
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  for (Index i = 0; i < n; ++i) zd[i] = xd[i] * yd[i];
}

void quotient(N_Vector x, N_Vector y, N_Vector z) {
  const Index n = length(x);
  const double *xd = data(x), *yd = data(y);
  double* zd = data(z);
  for (Index i = 0; i < n; ++i) zd[i] = xd[i] / yd[i];
}

void scale(sunrealtype c, N_Vector x, N_Vector z) {
  const Index n = length(x);
  const double* xd = data(x);
  double* zd = data(z);
  if (z == x) {
    for (Index i = 0; i < n; ++i) zd[i] *= c;
  } else if (c == 1.0) {
    for (Index i = 0; i < n; ++i) zd[i] = xd[i];
  } else if (c == -1.0) {
    for (Index i = 0; i < n; ++i) zd[i] = -xd[i];
  } else {
    for (Index i = 0; i < n; ++i) zd[i] = c * xd[i];
  }
}

void absolute(N_Vector x, N_Vector z) {
  const Index n = length(x);
  const double* xd = data(x);
  double* zd = data(z);
  for (Index i = 0; i < n; ++i) zd[i] = std::abs(xd[i]);
}

void inverse(N_Vector x, N_Vector z) {
  const Index n = length(x);
  const double* xd = data(x);
  double* zd = data(z);
  for (Index i = 0; i < n; ++i) zd[i] = 1.0 / xd[i];
}

void add_constant(N_Vector x, sunrealtype b, N_Vector z) {
  const Index n = length(x);
  const double* xd = data(x);
  double* zd = data(z);
  for (Index i = 0; i < n; ++i) zd[i] = xd[i] + b;
}

sunrealtype dot(N_Vector x, N_Vector y) {
  const Index n = length(x);
  const double *xd = data(x), *yd = data(y);
  double sum = 0.0;
  for (Index i = 0; i < n; ++i) sum += xd[i] * yd[i];
  return sum;
}

sunrealtype max_norm(N_Vector x) {
  const Index n = length(x);
  const double* xd = data(x);
  double largest = 0.0;
  for (Index i = 0; i < n; ++i) {
    if (std::abs(xd[i]) > largest) largest = std::abs(xd[i]);
  }
  return largest;
}

sunrealtype weighted_square_sum(N_Vector x, N_Vector w) {
  const Index n = length(x);
  const double *xd = data(x), *wd = data(w);
  double sum = 0.0;
  for (Index i = 0; i < n; ++i) {
    const double p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

double root(double x) {
  return x <= 0.0 ? 0.0 : std::sqrt(x);
}  // as SUNRsqrt

sunrealtype weighted_rms_norm(N_Vector x, N_Vector w) {
  return root(weighted_square_sum(x, w) / static_cast<double>(length(x)));
}

sunrealtype weighted_l2_norm(N_Vector x, N_Vector w) {
  return root(weighted_square_sum(x, w));
}

sunrealtype minimum(N_Vector x) {
  const Index n = length(x);
  const double* xd = data(x);
  double least = xd[0];
  for (Index i = 1; i < n; ++i) {
    if (xd[i] < least) least = xd[i];
  }
  return least;
}

sunrealtype l1_norm(N_Vector x) {
  const Index n = length(x);
  const double* xd = data(x);
  double sum = 0.0;
  for (Index i = 0; i < n; ++i) sum += std::abs(xd[i]);
  return sum;
}

}  // namespace

void use_compiled_operations(N_Vector v) {
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = linear_sum;
  ops->nvconst = constant;
  ops->nvprod = product;
  ops->nvdiv = quotient;
  ops->nvscale = scale;
  ops->nvabs = absolute;
  ops->nvinv = inverse;
  ops->nvaddconst = add_constant;
  ops->nvdotprod = dot;
  ops->nvmaxnorm = max_norm;
  ops->nvwrmsnorm = weighted_rms_norm;
  ops->nvmin = minimum;
  ops->nvwl2norm = weighted_l2_norm;
  ops->nvl1norm = l1_norm;
  ops->nvdotprodlocal = dot;
  ops->nvmaxnormlocal = max_norm;
  ops->nvminlocal = minimum;
  ops->nvl1normlocal = l1_norm;
  ops->nvwsqrsumlocal = weighted_square_sum;
}

}  // namespace knudsen::bvp::detail
