// Claims plugin API version 999; its registration must never be called.
#include <boost/dll/alias.hpp>
#include <cstdlib>

#include "mavex/core/plugin.h"

namespace probe {
const int api_version = 999;
const char* const build_id = MAVEX_BUILD_ID;
void Register(mavex::Registrar&) { std::abort(); }
}  // namespace probe

BOOST_DLL_ALIAS(probe::api_version, mavex_plugin_api)
BOOST_DLL_ALIAS(probe::build_id, mavex_plugin_build)
BOOST_DLL_ALIAS(probe::Register, mavex_register_plugins)
