#pragma once
/// \file config.hpp
/// How the library is compiled. Header-only (the default): every definition is in the headers,
/// compiled where it is used. Precompiled (RESECTION_PRECOMPILED, which the CMake option of
/// the same name defines for every user of the resection target): the double-precision pipeline
/// — solve(), solve_compact(), solve_batch(), assess(), the screening, simulate(), the closed-form
/// start and the file reader — is compiled once into the resection library, and the headers
/// only declare it, so that a file calling solve() compiles in a few seconds. The templates for
/// other scalar types are still available by including their definitions,
/// `<resection/impl/*_inl.hpp>`.

#ifdef RESECTION_PRECOMPILED
/// The library's non-template functions: defined in the library (precompiled), or inline.
#define RESECTION_INLINE
#else
#define RESECTION_INLINE inline
#endif
