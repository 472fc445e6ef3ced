#pragma once
// Explicit instantiation declarations of the library's heaviest templates for double, for the
// project's own programs (tests, resect): CMake force-includes this header into their sources
// (target resection_instantiations), and instantiations.cpp instantiates the templates once,
// instead of once per source file: the tests build in about half the time, which keeps CI under
// 15 minutes. The library itself stays header-only; its users are unaffected.

#include <resection/resection.hpp>
#include <resection/simulation.hpp>

#ifndef RESECTION_INSTANTIATE
#define RESECTION_EXTERN extern
#else
#define RESECTION_EXTERN
#endif

namespace resection {
RESECTION_EXTERN template Report<double> solve<double>(const Problem<double>&,
                                                       const ExteriorOrientation<double>&,
                                                       const Options<double>&);
RESECTION_EXTERN template Solution<double> solve_compact<double>(const Problem<double>&,
                                                                 const ExteriorOrientation<double>&,
                                                                 const Options<double>&);
RESECTION_EXTERN template Quality<double> assess<double>(const Problem<double>&,
                                                         const Report<double>&,
                                                         const QualityOptions<double>&);
RESECTION_EXTERN template SimulationReport<double> simulate<double>(
    const Problem<double>&, const ExteriorOrientation<double>&, const SimulationOptions<double>&,
    const Options<double>&);
// The double-only functions that are templates only so that they are compiled where called.
RESECTION_EXTERN template Report<double> solve<void>(const Problem<double>&,
                                                     const Options<double>&);
RESECTION_EXTERN template ClosedFormResult closed_form_start<void>(const Problem<double>&,
                                                                   const ClosedFormOptions&);
RESECTION_EXTERN template Screening<double> data_snooping<void>(const Problem<double>&,
                                                                const Options<double>&,
                                                                const QualityOptions<double>&);
RESECTION_EXTERN template Screening<double> robust_adjustment<void>(const Problem<double>&,
                                                                    const Options<double>&,
                                                                    const QualityOptions<double>&,
                                                                    const RobustOptions<double>&);
RESECTION_EXTERN template CameraConversion from_opencv<void>(const OpenCvCamera&, int, int, double,
                                                             int);
namespace detail {
RESECTION_EXTERN template void adjust_from<double>(const Problem<double>&, const PointScan<double>&,
                                                   const ExteriorOrientation<double>&,
                                                   const Options<double>&, Report<double>&);
RESECTION_EXTERN template Screening<double> data_snooping<double>(
    const Problem<double>&, const ExteriorOrientation<double>*, const Options<double>&,
    const QualityOptions<double>&);
RESECTION_EXTERN template Screening<double> robust_adjustment<double>(
    const Problem<double>&, const ExteriorOrientation<double>*, const Options<double>&,
    const QualityOptions<double>&, const RobustOptions<double>&);
}  // namespace detail
}  // namespace resection
