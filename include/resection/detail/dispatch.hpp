#pragma once
/// \file detail/dispatch.hpp
/// Run-time choice of code compiled for AVX2 and FMA. The build's flags stay those of the user
/// (no -march): on x86 with GCC or Clang, the adjustment of the seed's model in double
/// (gauss_newton.hpp) and its sums over the points (image_frame_sums.hpp) have a second copy
/// compiled for AVX2 and FMA (`__attribute__((target))`), taken when the CPU and the operating
/// system run them. The results of both copies agree to rounding (the AVX2 one adds in another
/// order and contracts a·b + c to one rounding), not bit for bit; within one process every
/// solver takes the same copy. Define RESECTION_NO_RUNTIME_DISPATCH to build the portable copy
/// alone (then equal bit for bit on every x86-64).

#if !defined(RESECTION_NO_RUNTIME_DISPATCH) && (defined(__GNUC__) || defined(__clang__)) && \
    (defined(__x86_64__) || defined(__i386__))
#define RESECTION_X86_DISPATCH 1
#else
#define RESECTION_X86_DISPATCH 0
#endif

namespace resection::detail {

#if RESECTION_X86_DISPATCH
/// Whether this CPU (and its operating system) runs AVX2 and FMA code; asked once.
inline bool has_avx2_fma() {
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return yes;
}
#endif

}  // namespace resection::detail
