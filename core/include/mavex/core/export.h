#pragma once
// libmavex_core is built with hidden visibility: only what is marked MAVEX_API is exported.
// Plugins are built the same way and export nothing but the aliases of MAVEX_PLUGIN_LIBRARY.
#define MAVEX_API __attribute__((visibility("default")))
