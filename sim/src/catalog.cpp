#include "mavex/sim/catalog.h"

#include <algorithm>
#include <boost/dll/runtime_symbol_info.hpp>

#include "mavex/core/config.h"
#include "mavex/core/errors.h"
#include "mavex/core/registry.h"

namespace mavex::sim {
namespace fs = std::filesystem;

std::vector<fs::path> WorldSearchPath() {
  std::vector<fs::path> folders = FoldersFromEnvironment("MAVEX_WORLD_PATH");
  const fs::path program_dir = boost::dll::program_location().parent_path().string();
  folders.push_back((program_dir / ".." / "share" / "mavex" / "worlds").lexically_normal());
  folders.emplace_back(MAVEX_SOURCE_WORLDS_DIR);
  return folders;
}

std::vector<std::string> ShippedWorlds() {
  std::vector<std::string> names;
  for (const fs::path& folder : WorldSearchPath()) {
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) continue;
    for (const auto& item : fs::directory_iterator(folder, ec)) {
      const std::string name = item.path().filename().string();
      if (fs::is_regular_file(item.path() / (name + ".yaml"), ec) &&
          std::find(names.begin(), names.end(), name) == names.end()) {
        names.push_back(name);
      }
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

fs::path ShippedWorldFile(const std::string& name) {
  for (const fs::path& folder : WorldSearchPath()) {
    const fs::path file = folder / name / (name + ".yaml");
    std::error_code ec;
    if (!name.empty() && name.find('/') == std::string::npos && fs::is_regular_file(file, ec)) return file;
  }
  const std::vector<std::string> names = ShippedWorlds();
  std::string message = "no shipped world '" + name + "'; shipped: " + JoinNames(names);
  if (auto guess = DidYouMean(name, names)) message += "; did you mean '" + *guess + "'?";
  throw ConfigError(message);
}

}  // namespace mavex::sim
