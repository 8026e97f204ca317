#pragma once
// Compiled versions of the serial N_Vector operations, for the vectors knudsen gives KINSOL and
// CVODES.
//
// Debian 12's SUNDIALS 6.4.1 is built without optimisation: its N_VProd_Serial keeps the loop
// counter and every pointer on the stack, about 20 instructions per element, and KINSOL spends
// most of its own time in such element loops (13% of a Fig. 8a solve). These do the same
// arithmetic in the same order — LinearSum and Scale with the library's special cases, the
// reductions summed from the first element on — so the results are the same to the bit (a test
// compares each with the library's own), and KINSOL's iterates do not change.

#include <nvector/nvector_serial.h>

namespace knudsen::bvp::detail {

// Replaces v's element-wise operations and reductions by the compiled ones. Vectors cloned from
// v afterwards (KINSOL's and CVODES's work vectors) inherit them.
void use_compiled_operations(N_Vector v);

}  // namespace knudsen::bvp::detail
