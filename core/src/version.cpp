#include "mavex/core/version.h"

namespace mavex {
const char* Version() { return MAVEX_VERSION; }
int PluginApiVersion() { return MAVEX_PLUGIN_API_VERSION; }
const char* BuildId() { return MAVEX_BUILD_ID; }
}  // namespace mavex
