#pragma once
// Finding the worlds mavex ships by name.
#include <filesystem>
#include <string>
#include <vector>

namespace mavex::sim {

/// Folders searched for shipped worlds, in order: MAVEX_WORLD_PATH (':'-separated), the
/// install's share/mavex/worlds beside the running libmavex_sim, the source tree's configs/worlds.
std::vector<std::filesystem::path> WorldSearchPath();

/// Names of the shipped worlds found (folders holding NAME/NAME.yaml), sorted.
std::vector<std::string> ShippedWorlds();

/// The file of a shipped world. Throws ConfigError listing the worlds found (with a
/// did-you-mean) when there is none of that name.
std::filesystem::path ShippedWorldFile(const std::string& name);

}  // namespace mavex::sim
