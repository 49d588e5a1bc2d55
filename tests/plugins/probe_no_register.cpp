// Exports the version and build id but no registration function.
#include <boost/dll/alias.hpp>

#include "mavex/core/version.h"

namespace probe {
const int api_version = MAVEX_PLUGIN_API_VERSION;
const char* const build_id = MAVEX_BUILD_ID;
}  // namespace probe

BOOST_DLL_ALIAS(probe::api_version, mavex_plugin_api)
BOOST_DLL_ALIAS(probe::build_id, mavex_plugin_build)
