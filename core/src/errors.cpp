#include "mavex/core/errors.h"

namespace mavex {
namespace {
std::string Join(const std::vector<Diagnostic>& diagnostics) {
  std::string text;
  for (const Diagnostic& d : diagnostics) {
    if (!text.empty()) text += '\n';
    text += d.ToString();
  }
  return text;
}
}  // namespace

std::string Diagnostic::ToString() const {
  std::string text = where;
  if (!key_path.empty()) text += (text.empty() ? "" : ": ") + key_path;
  return text + (text.empty() ? "" : ": ") + message;
}

Error::Error(const std::string& message) : std::runtime_error(message) {}
Error::~Error() = default;

ConfigError::ConfigError(std::vector<Diagnostic> diagnostics)
    : Error(Join(diagnostics)), diagnostics_(std::move(diagnostics)) {}
ConfigError::ConfigError(const std::string& message) : Error(message), diagnostics_{{"", "", message}} {}
ConfigError::~ConfigError() = default;

UsageError::UsageError(const std::string& message) : Error(message) {}
UsageError::~UsageError() = default;

PluginLoadError::PluginLoadError(const std::string& message) : Error(message) {}
PluginLoadError::~PluginLoadError() = default;

RuntimeError::RuntimeError(const std::string& message) : Error(message) {}
RuntimeError::~RuntimeError() = default;

}  // namespace mavex
