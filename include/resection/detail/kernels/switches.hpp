#pragma once
/// \file detail/kernels/switches.hpp
/// The speed kernels of the plain collinearity model, with a switch each. A kernel computes
/// what the plain reference written beside it computes (the same formula to rounding, tested in
/// tests/test_kernels.cpp), with fewer instructions; on by default, off the model takes the
/// reference. The switches exist so that resection-bench can time each kernel against its
/// reference in one run (`resection-bench --case kernels`) and the tests can compare the two;
/// users leave them alone. Set them before any adjustment runs: they are read unsynchronised.
/// Only the precompiled library (or a build that defines RESECTION_KERNEL_SWITCHES) reads them:
/// header-only, every kernel is on and the references are not even compiled (kSwitchable).

namespace resection::detail::kernels {

/// Whether the switches are read (else every kernel is on).
#if defined(RESECTION_PRECOMPILED) || defined(RESECTION_KERNEL_SWITCHES)
inline constexpr bool kSwitchable = true;
#else
inline constexpr bool kSwitchable = false;
#endif

/// Which kernels are used.
struct Switches {
  /// image_frame_sums.hpp: N = AᵀPA, AᵀPr and vᵀPv of the plain model from sums taken in the
  /// image frame, two points at a time (reference: Σ JᵀPJ of the collinearity Jacobian).
  bool image_frame_sums = true;
  /// image_frame_sums.hpp: its portable copy two points at a time (lanes.hpp), not one (where
  /// the AVX2 copy is not taken: another CPU, the header-only library, avx2 off).
  bool lanes = true;
  /// avx2.hpp: the adjustment of the plain model compiled for AVX2 and FMA, four points at a
  /// time (the precompiled library on x86-64, where the CPU runs it).
  bool avx2 = true;
};

/// The switches of this process.
inline Switches& switches() {
  static Switches s;
  return s;
}

}  // namespace resection::detail::kernels
