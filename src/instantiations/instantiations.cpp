// The one instantiation of the templates that instantiations.hpp declares extern (see there).
#define RESECTION_INSTANTIATE
#include "instantiations.hpp"
