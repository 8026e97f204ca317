#pragma once
// A SUNDIALS context for the lifetime of one solver object. SUNDIALS 7 changed the first argument
// of SUNContext_Create (a communicator instead of a pointer); this is the one place that knows.

#include <sundials/sundials_context.h>
#include <sundials/sundials_version.h>

namespace knudsen::bvp::detail {

class SundialsContext {
 public:
  SundialsContext() {
#if SUNDIALS_VERSION_MAJOR >= 7
    SUNContext_Create(SUN_COMM_NULL, &context_);
#else
    SUNContext_Create(nullptr, &context_);
#endif
  }
  ~SundialsContext() {
    SUNContext_Free(&context_);
  }
  SundialsContext(const SundialsContext&) = delete;
  SundialsContext& operator=(const SundialsContext&) = delete;
  operator SUNContext() const {
    return context_;
  }  // NOLINT: used where SUNDIALS wants one

 private:
  SUNContext context_ = nullptr;
};

}  // namespace knudsen::bvp::detail
