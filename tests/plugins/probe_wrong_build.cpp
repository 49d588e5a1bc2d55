// Right API version, but built (it says) by another compiler.
#include <boost/dll/alias.hpp>
#include <cstdlib>

#include "mavex/core/plugin.h"

namespace probe {
const int api_version = MAVEX_PLUGIN_API_VERSION;
const char* const build_id = "mavex 0.0.1; clang 99; libc++ 1";
void Register(mavex::Registrar&) { std::abort(); }
}  // namespace probe

BOOST_DLL_ALIAS(probe::api_version, mavex_plugin_api)
BOOST_DLL_ALIAS(probe::build_id, mavex_plugin_build)
BOOST_DLL_ALIAS(probe::Register, mavex_register_plugins)
