// The precompiled double pipeline (RESECTION_PRECOMPILED): the quality control and the
// screening (data snooping, robust estimation).
#include <resection/impl/outliers_inl.hpp>
#include <resection/impl/quality_inl.hpp>

namespace resection {
template class PointAssessor<double>;
template Quality<double> assess<double>(const Problem<double>&, const Report<double>&,
                                        const QualityOptions<double>&);
template bool reject_spoilt_fit<double>(const Problem<double>&, const Options<double>&,
                                        const QualityOptions<double>&, Report<double>&);
template Screening<double> data_snooping<double>(const Problem<double>&,
                                                 const ExteriorOrientation<double>&,
                                                 const Options<double>&,
                                                 const QualityOptions<double>&);
template Screening<double> data_snooping<double>(const Problem<double>&, const Options<double>&,
                                                 const QualityOptions<double>&);
template Screening<double> robust_adjustment<double>(const Problem<double>&,
                                                     const ExteriorOrientation<double>&,
                                                     const Options<double>&,
                                                     const QualityOptions<double>&,
                                                     const RobustOptions<double>&);
template Screening<double> robust_adjustment<double>(const Problem<double>&, const Options<double>&,
                                                     const QualityOptions<double>&,
                                                     const RobustOptions<double>&);
}  // namespace resection
