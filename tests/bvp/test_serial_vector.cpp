// The compiled serial N_Vector operations (bvp/src/serial_vector.hpp) against SUNDIALS' own: the
// same results to the bit, for every special case of LinearSum and Scale and with the output
// aliasing an input, so that swapping them in cannot change KINSOL's iterates.

#include <doctest/doctest.h>

#include <cstring>
#include <random>
#include <vector>

#include "../../bvp/src/serial_vector.hpp"
#include "../../bvp/src/sundials_context.hpp"

namespace {

using knudsen::bvp::detail::SundialsContext;
using knudsen::bvp::detail::use_compiled_operations;

constexpr sunindextype n = 37;

struct Vectors {
  explicit Vectors(SUNContext context) {
    for (N_Vector* v : {&x, &y, &z, &w}) *v = N_VNew_Serial(n, context);
    mine = N_VNew_Serial(n, context);
    use_compiled_operations(mine);
    for (N_Vector* v : {&mx, &my, &mz, &mw}) *v = N_VClone(mine);  // inherit the operations
  }
  ~Vectors() {
    for (N_Vector v : {x, y, z, w, mine, mx, my, mz, mw}) N_VDestroy(v);
  }
  Vectors(const Vectors&) = delete;
  Vectors& operator=(const Vectors&) = delete;

  // The same random data in the library's vectors and in the compiled ones.
  void fill(unsigned seed) {
    std::mt19937_64 random(seed);
    std::normal_distribution<double> normal;
    for (auto [a, b] : {std::pair{x, mx}, {y, my}, {z, mz}, {w, mw}}) {
      for (sunindextype i = 0; i < n; ++i) NV_Ith_S(a, i) = NV_Ith_S(b, i) = normal(random);
    }
  }
  static bool same(N_Vector a, N_Vector b) {
    return std::memcmp(NV_DATA_S(a), NV_DATA_S(b), n * sizeof(double)) == 0;
  }

  N_Vector x, y, z, w;            // SUNDIALS' operations
  N_Vector mine, mx, my, mz, mw;  // the compiled ones
};

bool bitwise_equal(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

}  // namespace

TEST_CASE("the compiled serial vector operations give SUNDIALS' results to the bit") {
  SundialsContext context;
  Vectors v(context);
  const bool compiled_in_use = v.mx->ops->nvprod != v.x->ops->nvprod;
  REQUIRE(compiled_in_use);
  const double c = 0.7311, d = -2.25;
  const std::vector<std::pair<double, double>> coefficients = {
      {1, 1}, {1, -1}, {-1, 1}, {1, c}, {c, 1}, {-1, c}, {c, -1},
      {c, c}, {c, -c}, {c, d},  {0, c}, {c, 0}, {-1, -1}};
  unsigned seed = 1;
  for (const auto& [a, b] : coefficients) {
    for (int alias = 0; alias < 3; ++alias) {  // z separate, z = x, z = y
      CAPTURE(a);
      CAPTURE(b);
      CAPTURE(alias);
      v.fill(seed++);
      N_Vector za = alias == 1 ? v.x : alias == 2 ? v.y : v.z;
      N_Vector zb = alias == 1 ? v.mx : alias == 2 ? v.my : v.mz;
      N_VLinearSum_Serial(a, v.x, b, v.y, za);
      N_VLinearSum(a, v.mx, b, v.my, zb);
      CHECK(Vectors::same(za, zb));
    }
  }
  for (double s : {1.0, -1.0, c}) {
    for (bool in_place : {false, true}) {
      CAPTURE(s);
      CAPTURE(in_place);
      v.fill(seed++);
      N_VScale_Serial(s, v.x, in_place ? v.x : v.z);
      N_VScale(s, v.mx, in_place ? v.mx : v.mz);
      CHECK(Vectors::same(in_place ? v.x : v.z, in_place ? v.mx : v.mz));
    }
  }
  v.fill(seed++);
  N_VProd_Serial(v.x, v.y, v.z);
  N_VProd(v.mx, v.my, v.mz);
  CHECK(Vectors::same(v.z, v.mz));
  N_VDiv_Serial(v.x, v.y, v.w);
  N_VDiv(v.mx, v.my, v.mw);
  CHECK(Vectors::same(v.w, v.mw));
  N_VAbs_Serial(v.x, v.z);
  N_VAbs(v.mx, v.mz);
  CHECK(Vectors::same(v.z, v.mz));
  N_VInv_Serial(v.y, v.z);
  N_VInv(v.my, v.mz);
  CHECK(Vectors::same(v.z, v.mz));
  N_VAddConst_Serial(v.x, d, v.z);
  N_VAddConst(v.mx, d, v.mz);
  CHECK(Vectors::same(v.z, v.mz));
  N_VConst_Serial(c, v.z);
  N_VConst(c, v.mz);
  CHECK(Vectors::same(v.z, v.mz));
  v.fill(seed++);
  CHECK(bitwise_equal(N_VDotProd_Serial(v.x, v.y), N_VDotProd(v.mx, v.my)));
  CHECK(bitwise_equal(N_VMaxNorm_Serial(v.x), N_VMaxNorm(v.mx)));
  CHECK(bitwise_equal(N_VWrmsNorm_Serial(v.x, v.y), N_VWrmsNorm(v.mx, v.my)));
  CHECK(bitwise_equal(N_VWL2Norm_Serial(v.x, v.y), N_VWL2Norm(v.mx, v.my)));
  CHECK(bitwise_equal(N_VMin_Serial(v.x), N_VMin(v.mx)));
  CHECK(bitwise_equal(N_VL1Norm_Serial(v.x), N_VL1Norm(v.mx)));
  CHECK(bitwise_equal(N_VWSqrSumLocal_Serial(v.x, v.y), N_VWSqrSumLocal(v.mx, v.my)));
  CHECK(bitwise_equal(N_VDotProdLocal(v.mx, v.my), N_VDotProd_Serial(v.x, v.y)));
  CHECK(bitwise_equal(N_VMaxNormLocal(v.mx), N_VMaxNorm_Serial(v.x)));
  CHECK(bitwise_equal(N_VMinLocal(v.mx), N_VMin_Serial(v.x)));
  CHECK(bitwise_equal(N_VL1NormLocal(v.mx), N_VL1Norm_Serial(v.x)));
}
