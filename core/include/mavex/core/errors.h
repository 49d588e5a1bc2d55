#pragma once
// Exceptions of mavex. Expected outcomes (no path, no frontier) are status values, never these.
// All are defined in libmavex_core, so a plugin's throw is caught by type in the host.
#include <stdexcept>
#include <string>
#include <vector>

#include "mavex/core/export.h"

namespace mavex {

/// Base of every mavex exception.
class MAVEX_API Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message);
  ~Error() override;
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

}  // namespace mavex
