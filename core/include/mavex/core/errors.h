#pragma once
// Exceptions of mavex. Expected outcomes (no path, no frontier) are status values, never these.
// All are defined in libmavex_core, so a plugin's throw is caught by type in the host.
#include <stdexcept>
#include <string>
#include <vector>

#include "mavex/core/export.h"

namespace mavex {

/// Called in a catch block: rethrows the exception in flight with its source named in front of
/// its message, "origin: message" (origin: "goal_selector (frontier_entropy, /path/lib.so)"), as
/// the same mavex type (a ConfigError stays a ConfigError: exit code 2); any other exception
/// becomes a RuntimeError saying what it was. An exception that already names a source (from a
/// plugin called by another) goes on unchanged, and so does everything when `origin` is empty.
[[noreturn]] MAVEX_API void RethrowFrom(const std::string& origin);

/// Base of every mavex exception.
class MAVEX_API Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message);
  ~Error() override;
  /// The plugin it came out of, as "block (plugin, library)", once the host named it (RethrowFrom);
  /// empty before.
  const std::string& origin() const { return origin_; }

 private:
  friend void RethrowFrom(const std::string& origin);
  std::string origin_;
};

/// One problem found in a configuration, with where it was found.
struct Diagnostic {
  std::string where;     // "file.yaml:14:5", or "--set a.b=value" for an override
  std::string key_path;  // "path_planner.goal_bias"
  std::string message;   // what was found and what is allowed
  /// "where: key_path: message".
  MAVEX_API std::string ToString() const;
};

/// Bad configuration: carries every problem found, so that a file is reported at once.
/// Exit code 2 in the CLI.
class MAVEX_API ConfigError : public Error {
 public:
  explicit ConfigError(std::vector<Diagnostic> diagnostics);
  explicit ConfigError(const std::string& message);  // a problem with no file position
  ~ConfigError() override;
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<Diagnostic> diagnostics_;
};

/// An interface called against its contract (non-finite pose, wrong image size, missing
/// collaborator in the Context). A bug in the caller, never an expected outcome.
class MAVEX_API UsageError : public Error {
 public:
  explicit UsageError(const std::string& message);
  ~UsageError() override;
};

/// A plugin library that cannot be used: not found, not a mavex plugin, wrong API version or
/// build, a failing registration, a name registered twice. Exit code 3 in the CLI.
class MAVEX_API PluginLoadError : public Error {
 public:
  explicit PluginLoadError(const std::string& message);
  ~PluginLoadError() override;
};

/// A failure while running (I/O, a plugin failing at run time). Exit code 3 in the CLI.
class MAVEX_API RuntimeError : public Error {
 public:
  explicit RuntimeError(const std::string& message);
  ~RuntimeError() override;
};

/// The base of every role (Map, Sensor, Vehicle, PathPlanner, GoalSelector, Utility): the name
/// the host gave the object, which its interface's calls put on what they throw.
class MAVEX_API PluginObject {
 public:
  virtual ~PluginObject();
  /// "block (plugin, library)", set by Registry::Create; empty for an object made otherwise.
  const std::string& origin() const { return origin_; }

 protected:
  PluginObject() = default;
  PluginObject(const PluginObject&) = delete;
  PluginObject& operator=(const PluginObject&) = delete;
  /// Runs a plugin's hook; what it throws is rethrown naming this object (RethrowFrom).
  template <class F>
  decltype(auto) Guarded(F&& hook) const {
    try {
      return hook();
    } catch (...) {
      RethrowFrom(origin_);
    }
  }

 private:
  friend class Registry;
  std::string origin_;
};

}  // namespace mavex
