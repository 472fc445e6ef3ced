// The precompiled library (RESECTION_PRECOMPILED): the observation-file reader, COLMAP's
// models and P3P (the library's non-template functions).
#include <resection/impl/colmap_inl.hpp>
#include <resection/impl/io_inl.hpp>
#include <resection/impl/p3p_inl.hpp>

namespace resection {
template Vector3<double> bearing<double>(const InteriorOrientation<double>&,
                                         const Vector2<double>&);
template int p3p<double>(const std::array<Vector3<double>, 3>&,
                         const std::array<Vector3<double>, 3>&,
                         std::array<ExteriorOrientation<double>, 4>&);
}  // namespace resection
