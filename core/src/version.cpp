#include "mavex/core/version.h"

#include "mavex_source_id.h"

namespace mavex {
const char* Version() { return MAVEX_VERSION; }
int PluginApiVersion() { return MAVEX_PLUGIN_API_VERSION; }
const char* BuildId() { return MAVEX_BUILD_ID; }
const char* SourceId() { return MAVEX_SOURCE_ID; }
}  // namespace mavex
