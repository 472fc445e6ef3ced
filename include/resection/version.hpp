#pragma once
/// \file version.hpp
/// The one source of the library's version; CMake reads these three macros from here.

#define RESECTION_VERSION_MAJOR 0
#define RESECTION_VERSION_MINOR 1
#define RESECTION_VERSION_PATCH 0

#define RESECTION_DETAIL_STR2(x) #x
#define RESECTION_DETAIL_STR(x) RESECTION_DETAIL_STR2(x)

/// "MAJOR.MINOR.PATCH"
#define RESECTION_VERSION_STRING                                              \
  RESECTION_DETAIL_STR(RESECTION_VERSION_MAJOR)                               \
  "." RESECTION_DETAIL_STR(RESECTION_VERSION_MINOR) "." RESECTION_DETAIL_STR( \
      RESECTION_VERSION_PATCH)

namespace resection {
/// The library version as "MAJOR.MINOR.PATCH".
inline constexpr const char* version_string = RESECTION_VERSION_STRING;
}  // namespace resection
