#include "mavex/core/registry.h"

#include <dlfcn.h>

#include <algorithm>
#include <boost/dll/runtime_symbol_info.hpp>
#include <boost/dll/shared_library.hpp>
#include <cstdlib>
#include <cstring>
#include <set>

#include "elf_check.h"
#include "mavex/core/errors.h"
#include "mavex/core/version.h"

namespace mavex {
namespace fs = std::filesystem;

std::vector<fs::path> FoldersFromEnvironment(const char* variable) {
  std::vector<fs::path> folders;
  const char* value = std::getenv(variable);
  if (!value) return folders;
  const std::string text = value;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find(':', begin), text.size());
    if (end > begin) folders.emplace_back(text.substr(begin, end - begin));
    begin = end + 1;
  }
  return folders;
}

Registry::Registry() = default;
Registry::~Registry() = default;

std::vector<fs::path> Registry::SearchPath(const std::vector<fs::path>& config_paths) {
  std::vector<fs::path> folders = config_paths;
  for (fs::path& folder : FoldersFromEnvironment("MAVEX_PLUGIN_PATH")) folders.push_back(std::move(folder));
  // The folder of the running libmavex_core: the build tree's lib/ or the install's lib/.
  const fs::path core_dir = boost::dll::this_line_location().parent_path().string();
  folders.push_back(core_dir / MAVEX_PLUGIN_SUBDIR);
  // The install prefix, unless this is the build tree (whose plugins must not mix with an
  // installed, possibly older, set).
  std::error_code ec;
  if (!fs::equivalent(core_dir, MAVEX_BUILD_LIB_DIR, ec)) folders.emplace_back(MAVEX_INSTALL_PLUGIN_DIR);

  std::vector<fs::path> unique;
  std::set<fs::path> seen;
  for (const fs::path& folder : folders) {
    const fs::path key = fs::weakly_canonical(folder, ec);
    if (seen.insert(ec ? folder : key).second) unique.push_back(folder);
  }
  return unique;
}

void Registry::LoadLibrary(const fs::path& file) {
  const std::string name = file.string();
  std::error_code fs_error;
  if (!fs::is_regular_file(file, fs_error)) throw PluginLoadError(name + ": plugin library not found");
  const std::string problem = elf::SharedObjectProblem(file);
  if (!problem.empty()) throw PluginLoadError(name + ": not a shared library of this machine: " + problem);

  auto library = std::make_shared<boost::dll::shared_library>();
  boost::dll::fs::error_code error;
  library->load(boost::dll::fs::path(name), boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local, error);
  if (error) {
    // Boost's error code says little ("Bad file descriptor"); the dynamic loader's own words name
    // the undefined symbol or missing dependency. A second dlopen gives them: it fails the same
    // way, before any of the library's code runs.
    std::string why = error.message();
    if (void* handle = ::dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL)) {
      ::dlclose(handle);
    } else if (const char* text = ::dlerror()) {
      why = text;
    }
    throw PluginLoadError(name + ": cannot be loaded as a shared library (" + why + "); `ldd -r " + name +
                          "` lists what it lacks");
  }
#ifdef MAVEX_KEEP_PLUGINS_LOADED
  // Sanitizer builds: a library stays mapped to the end, so LeakSanitizer can still see (and
  // name) what its registrations hold; unloaded, those look leaked from an unknown module.
  ::dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
#endif
  if (!library->has("mavex_plugin_api")) {
    throw PluginLoadError(name +
                          ": not a mavex plugin library: it exports no 'mavex_plugin_api' "
                          "(a plugin library ends with MAVEX_PLUGIN_LIBRARY(...))");
  }
  const int api = library->get_alias<const int>("mavex_plugin_api");
  if (api != MAVEX_PLUGIN_API_VERSION) {
    throw PluginLoadError(name + ": plugin API version " + std::to_string(api) + ", but this mavex (" + MAVEX_VERSION +
                          ") has plugin API version " + std::to_string(MAVEX_PLUGIN_API_VERSION) +
                          "; rebuild the plugin against this mavex");
  }
  if (!library->has("mavex_plugin_build")) {
    throw PluginLoadError(name + ": exports no 'mavex_plugin_build' (build id); rebuild it with MAVEX_PLUGIN_LIBRARY");
  }
  const char* build = library->get_alias<const char* const>("mavex_plugin_build");
  if (!build || std::strcmp(build, BuildId()) != 0) {
    throw PluginLoadError(name + ": built as '" + std::string(build ? build : "?") + "', but this mavex is '" +
                          BuildId() + "'; plugins must be built with the host's mavex, compiler and standard library");
  }
  if (!library->has("mavex_register_plugins")) {
    throw PluginLoadError(name + ": exports no 'mavex_register_plugins' (registration function)");
  }
  auto& register_plugins = library->get_alias<void(Registrar&)>("mavex_register_plugins");

  Registrar registrar;  // after `library`: its entries (plugin code) are destroyed first
  try {
    register_plugins(registrar);
  } catch (const std::exception& e) {
    throw PluginLoadError(name + ": registration failed: " + e.what());
  } catch (...) {
    throw PluginLoadError(name + ": registration failed with an exception that is not a std::exception");
  }

  std::set<std::string> in_this_library;
  for (PluginEntry& entry : registrar.entries()) {
    const std::string& plugin = entry.info.name;
    const bool valid =
        !plugin.empty() && plugin.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_/") == std::string::npos;
    if (!valid) {
      throw PluginLoadError(name + ": invalid plugin name '" + plugin +
                            "' (allowed: a-z, 0-9, '_', '/' as in vendor/name)");
    }
    if (!in_this_library.insert(plugin).second) {
      throw PluginLoadError(name + ": registers plugin '" + plugin + "' twice");
    }
    for (const Entry& existing : entries_) {
      if (existing.plugin.info.name == plugin) {
        throw PluginLoadError("plugin '" + plugin + "' is registered by both " + existing.plugin.info.library + " (" +
                              ToString(existing.plugin.info.role) + ") and " + name + " (" + ToString(entry.info.role) +
                              ")");
      }
    }
    entry.info.library = name;
  }
  std::shared_ptr<const void> holder = library;
  libraries_.push_back(holder);
  library_files_.push_back(file);
  for (PluginEntry& entry : registrar.entries()) entries_.push_back(Entry{std::move(entry), holder});
}

void Registry::LoadFolders(const std::vector<fs::path>& folders) {
  std::set<std::string> seen_names;
  for (const fs::path& file : library_files_) seen_names.insert(file.filename().string());
  std::vector<std::string> failures;
  for (const fs::path& folder : folders) {
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) continue;
    if (elf::IsSystemLibraryFolder(folder)) {
      failures.push_back(folder.string() +
                         ": a system library folder (it holds libc.so.6), not a plugin folder: each of its libraries "
                         "would be loaded and its code run; plugin folders hold mavex plugins only "
                         "(lib/mavex/plugins of an install)");
      continue;
    }
    std::vector<fs::path> files;
    for (const auto& item : fs::directory_iterator(folder, ec)) {
      if (item.is_regular_file(ec) && item.path().extension() == ".so") files.push_back(item.path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      if (!seen_names.insert(file.filename().string()).second) continue;
      try {
        LoadLibrary(file);
      } catch (const PluginLoadError& e) {
        failures.push_back(e.what());
      }
    }
  }
  if (!failures.empty()) {
    std::string message;
    for (const std::string& failure : failures) message += (message.empty() ? "" : "\n") + failure;
    throw PluginLoadError(message);
  }
}

const PluginEntry* Registry::Find(Role role, const std::string& name) const {
  for (const Entry& entry : entries_) {
    if (entry.plugin.info.role == role && entry.plugin.info.name == name) return &entry.plugin;
  }
  return nullptr;
}

std::vector<const PluginInfo*> Registry::List() const {
  std::vector<const PluginInfo*> list;
  for (const Entry& entry : entries_) list.push_back(&entry.plugin.info);
  std::sort(list.begin(), list.end(), [](const PluginInfo* a, const PluginInfo* b) {
    return a->role != b->role ? a->role < b->role : a->name < b->name;
  });
  return list;
}

std::vector<std::string> Registry::Names(Role role) const {
  std::vector<std::string> names;
  for (const Entry& entry : entries_) {
    if (entry.plugin.info.role == role) names.push_back(entry.plugin.info.name);
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<Role> Registry::RolesOf(const std::string& name) const {
  std::vector<Role> roles;
  for (const Entry& entry : entries_) {
    if (entry.plugin.info.name == name) roles.push_back(entry.plugin.info.role);
  }
  return roles;
}

void* Registry::CreateRaw(Role role, const std::string& name, const ConfigBlock& block, const Context& context,
                          std::shared_ptr<const void>& library, std::string& origin) const {
  const Entry* found = nullptr;
  for (const Entry& entry : entries_) {
    if (entry.plugin.info.role == role && entry.plugin.info.name == name) found = &entry;
  }
  if (!found) {
    throw ConfigError(block.path + ": no " + ToString(role) + " plugin '" + name +
                      "'; registered: " + JoinNames(Names(role)));
  }
  library = found->library;
  origin = block.path + " (" + name + ", " + found->plugin.info.library + ")";
  try {
    return found->plugin.create(block, context);
  } catch (...) {
    RethrowFrom(origin);
  }
}

const char* ToString(Role role) {
  switch (role) {
    case Role::kMap:
      return "map";
    case Role::kSensor:
      return "sensor";
    case Role::kVehicle:
      return "vehicle";
    case Role::kGoalSelector:
      return "goal_selector";
    case Role::kPathPlanner:
      return "path_planner";
    case Role::kUtility:
      return "utility";
  }
  return "invalid";
}

const std::vector<Role>& AllRoles() {
  static const std::vector<Role> roles{Role::kMap,          Role::kSensor,      Role::kVehicle,
                                       Role::kGoalSelector, Role::kPathPlanner, Role::kUtility};
  return roles;
}

}  // namespace mavex
