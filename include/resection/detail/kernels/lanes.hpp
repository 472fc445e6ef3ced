#pragma once
/// \file detail/kernels/lanes.hpp
/// Two doubles side by side, for the kernels that take two points at a time: one SSE2 or NEON
/// register, as GCC's and Clang's vector extension (element-wise + − × ÷ in packed
/// instructions, without -march, and no template to instantiate). Other compilers have no lanes
/// (RESECTION_HAVE_LANES is 0): the kernels then take their scalar reference.

#if defined(__GNUC__) || defined(__clang__)
#define RESECTION_HAVE_LANES 1

namespace resection::detail::kernels {

/// Two doubles, lane 0 and lane 1 (x[0], x[1]).
typedef double Lanes __attribute__((vector_size(16)));

/// Both lanes set to v.
inline Lanes splat(double v) {
  return Lanes{v, v};
}

/// x[0] + x[1].
inline double lane_sum(Lanes x) {
  return x[0] + x[1];
}

}  // namespace resection::detail::kernels

#else
#define RESECTION_HAVE_LANES 0
#endif
