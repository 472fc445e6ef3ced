// The precompiled double pipeline (RESECTION_PRECOMPILED): solve() from an approximation and
// without one, with everything they instantiate (the plain and the general model, the closed-form
// start, the alternatives).
#include <resection/impl/closed_form_inl.hpp>
#include <resection/impl/solve_inl.hpp>

namespace resection {
template Report<double> solve<double>(const Problem<double>&, const ExteriorOrientation<double>&,
                                      const Options<double>&);
template Report<double> solve<double>(const Problem<double>&, const Options<double>&);
template ClosedFormResult closed_form_start<double>(const Problem<double>&,
                                                    const ClosedFormOptions&);
}  // namespace resection
