// The precompiled double pipeline (RESECTION_PRECOMPILED): solve_compact(), solve_batch() and
// the Monte-Carlo simulation.
#include <resection/impl/batch_inl.hpp>
#include <resection/impl/simulation_inl.hpp>

namespace resection {
template Solution<double> solve_compact<double>(const Problem<double>&,
                                                const ExteriorOrientation<double>&,
                                                const Options<double>&);
template void solve_batch<double>(const std::vector<Problem<double>>&,
                                  const std::vector<ExteriorOrientation<double>>&,
                                  std::vector<Solution<double>>&, const Options<double>&, int);
template std::vector<Solution<double>> solve_batch<double>(
    const std::vector<Problem<double>>&, const std::vector<ExteriorOrientation<double>>&,
    const Options<double>&, int);
template Problem<double> noise_free_problem<double>(const Problem<double>&,
                                                    const ExteriorOrientation<double>&);
template SimulationReport<double> simulate<double>(const Problem<double>&,
                                                   const ExteriorOrientation<double>&,
                                                   const SimulationOptions<double>&,
                                                   const Options<double>&);
}  // namespace resection
