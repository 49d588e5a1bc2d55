#include "mavex/core/context.h"

#include <iostream>

#include "mavex/core/config.h"
#include "mavex/core/errors.h"

namespace mavex {
namespace {

template <class T>
T& Require(T* part, const Context& context, const char* what) {
  if (!part) {
    throw UsageError("plugin of block '" + context.block + "' needs the " + what +
                     ", which the host did not provide (see the construction order in context.h)");
  }
  return *part;
}

const char* LevelName(LogLevel level) {
  switch (level) {
    case LogLevel::kDebug:
      return "debug";
    case LogLevel::kInfo:
      return "info";
    case LogLevel::kWarning:
      return "warning";
    case LogLevel::kError:
      return "error";
  }
  return "log";
}

}  // namespace

Logger::~Logger() = default;

void StderrLogger::Log(LogLevel level, std::string_view message) {
  if (level < min_level_) return;
  std::cerr << "mavex: " << LevelName(level) << ": " << message << '\n';
}

const World& Context::world() const { return Require(world_ptr, *this, "world"); }
const Map& Context::map() const { return Require(map_ptr, *this, "map"); }
const Sensor& Context::sensor() const { return Require(sensor_ptr, *this, "sensor"); }
const Vehicle& Context::vehicle() const { return Require(vehicle_ptr, *this, "vehicle"); }
PathPlanner& Context::path_planner() const { return Require(path_planner_ptr, *this, "path planner"); }

Utility& Context::utility(const std::string& name) const {
  const auto& table = Require(utilities_ptr, *this, "utilities");
  const auto it = table.find(name);
  if (it == table.end() || !it->second) {
    std::vector<std::string> names;
    for (const auto& [key, value] : table) names.push_back(key);
    std::string message = block + ": no utility '" + name + "' under utilities:; defined: " + JoinNames(names);
    if (auto guess = DidYouMean(name, names)) message += "; did you mean '" + *guess + "'?";
    throw ConfigError(message);
  }
  return *it->second;
}

Logger& Context::log() const {
  static StderrLogger fallback;
  return logger ? *logger : fallback;
}

std::uint64_t Context::PluginSeed() const {
  // FNV-1a over the block path, mixed with the seed by SplitMix64: stable across platforms.
  std::uint64_t hash = 1469598103934665603ull;
  for (const char c : block) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  std::uint64_t z = seed + 0x9e3779b97f4a7c15ull * (hash | 1);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

}  // namespace mavex
