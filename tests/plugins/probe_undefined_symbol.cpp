// A plugin library that calls a function defined nowhere: dlopen (RTLD_NOW) refuses it with
// "undefined symbol", which the loader must report in dlerror()'s own words.
#include "mavex/core/plugin.h"

extern "C" int mavex_probe_function_defined_nowhere();

namespace probe {
void Register(mavex::Registrar&) { mavex_probe_function_defined_nowhere(); }
}  // namespace probe

MAVEX_PLUGIN_LIBRARY(probe::Register)
