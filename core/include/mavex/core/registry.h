#pragma once
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "mavex/core/config.h"
#include "mavex/core/context.h"
#include "mavex/core/export.h"
#include "mavex/core/plugin.h"

namespace mavex {

/// The folders of a ':'-separated search-path variable (MAVEX_PLUGIN_PATH, MAVEX_WORLD_PATH),
/// empty entries dropped; none when it is unset.
MAVEX_API std::vector<std::filesystem::path> FoldersFromEnvironment(const char* variable);

/// Deletes a plugin object, then lets its library go: the object never outlives its code.
struct PluginDeleter {
  std::shared_ptr<const void> library;
  template <class T>
  void operator()(T* object) const {
    delete object;  // virtual destructor: runs the plugin's code, still loaded
  }
};

/// An object made by a plugin; keeps the plugin's library loaded while it lives.
template <class T>
using Handle = std::unique_ptr<T, PluginDeleter>;

/// Loads plugin libraries (Boost.DLL) and makes objects by registered name.
///
/// Loading checks, in order: the `mavex_plugin_api` version, the build id (compiler, standard
/// library, mavex version), then calls `mavex_register_plugins`. Any failure raises
/// PluginLoadError naming the file; nothing of a failing library is registered. Libraries are
/// never unloaded while the Registry or an object made from them lives.
/// Not thread-safe while loading; const lookups and Create() may run concurrently.
class MAVEX_API Registry {
 public:
  Registry();
  ~Registry();
  Registry(const Registry&) = delete;
  Registry& operator=(const Registry&) = delete;

  /// The folders searched for plugin libraries, in order: `config_paths` (a config's
  /// plugin_paths, already resolved), the entries of MAVEX_PLUGIN_PATH (':'-separated), the
  /// plugin folder beside the running libmavex_core (lib/mavex/plugins: the build tree when run
  /// from it, else the install), and the install prefix's plugin folder. Duplicates removed.
  static std::vector<std::filesystem::path> SearchPath(const std::vector<std::filesystem::path>& config_paths = {});

  /// Loads one library. Throws PluginLoadError.
  void LoadLibrary(const std::filesystem::path& file);
  /// Loads every "*.so" of the folders, each folder in name order. A file name met again in a
  /// later folder is skipped (the earlier folder wins); missing folders are skipped. Throws
  /// PluginLoadError listing every library that failed, after trying them all.
  void LoadFolders(const std::vector<std::filesystem::path>& folders);

  /// Null when no plugin of that role has that name.
  const PluginEntry* Find(Role role, const std::string& name) const;
  /// Every plugin, sorted by role then name.
  std::vector<const PluginInfo*> List() const;
  /// Registered names of one role, sorted.
  std::vector<std::string> Names(Role role) const;
  /// Roles for which `name` is registered (to tell "wrong block" from "no such plugin").
  std::vector<Role> RolesOf(const std::string& name) const;
  const std::vector<std::filesystem::path>& libraries() const { return library_files_; }

  /// Makes a `name` object of Base's role from `block`. Throws ConfigError for an unknown name
  /// or a bad block; what the plugin's constructor throws comes out naming the block, the plugin
  /// and its library ("goal_selector (frontier_entropy, /path/lib.so): ..."), as the same mavex
  /// type (RethrowFrom), and so does what its work calls throw later (PluginObject::origin()).
  template <class Base>
  Handle<Base> Create(const std::string& name, const ConfigBlock& block, const Context& context) const {
    std::shared_ptr<const void> library;
    std::string origin;
    void* object = CreateRaw(RoleOf<Base>::value, name, block, context, library, origin);
    Handle<Base> handle(static_cast<Base*>(object), PluginDeleter{std::move(library)});
    static_cast<PluginObject&>(*handle).origin_ = std::move(origin);
    return handle;
  }

 private:
  struct Entry {
    PluginEntry plugin;
    std::shared_ptr<const void> library;
  };
  void* CreateRaw(Role role, const std::string& name, const ConfigBlock& block, const Context& context,
                  std::shared_ptr<const void>& library, std::string& origin) const;

  // Declared before the entries: members are destroyed in reverse, so the factories (code of
  // the libraries) go first and the libraries after.
  std::vector<std::shared_ptr<const void>> libraries_;
  std::vector<std::filesystem::path> library_files_;
  std::vector<Entry> entries_;
};

}  // namespace mavex
