#pragma once
// What the fuzz targets share (tests/fuzz/README.md). The rule every target checks: a parser
// given any bytes returns, or throws ConfigError or RuntimeError, whose message is for the user.
// Any other exception (it ends the process), a crash, a sanitizer report or a hang is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "mavex/core/errors.h"
#include "mavex/core/registry.h"

namespace mavex::fuzz {

inline std::string Text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// A folder of this process's own for files a parser reads by name (left for the OS to clean).
inline const std::filesystem::path& Folder() {
  static const std::filesystem::path folder = [] {
    const auto path = std::filesystem::temp_directory_path() / ("mavex-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path);
    return path;
  }();
  return folder;
}

/// The input as the file Folder()/name.
inline std::filesystem::path WriteInput(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const std::filesystem::path file = Folder() / name;
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), size);
  return file;
}

/// The shipped plugins, loaded once (never unloaded: plugin code must outlive every object).
inline mavex::Registry& ShippedPlugins() {
  static mavex::Registry& registry = *[] {
    auto* shipped = new mavex::Registry;
    shipped->LoadFolders(mavex::Registry::SearchPath());
    return shipped;
  }();
  return registry;
}

/// Runs `parse`; the errors a user is meant to see end it quietly.
template <class F>
int ParseExpectingUserErrors(F&& parse) {
  try {
    parse();
  } catch (const ConfigError&) {
  } catch (const RuntimeError&) {
  }
  return 0;
}

}  // namespace mavex::fuzz
