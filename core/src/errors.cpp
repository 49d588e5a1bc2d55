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

void RethrowFrom(const std::string& origin) {
  const auto named = [&origin](const std::string& message) { return origin + ": " + message; };
  try {
    throw;
  } catch (const Error& e) {
    if (origin.empty() || !e.origin().empty()) throw;
    try {
      throw;
    } catch (const ConfigError& c) {
      std::vector<Diagnostic> diagnostics = c.diagnostics();
      for (Diagnostic& d : diagnostics) d.where = d.where.empty() ? origin : named(d.where);
      ConfigError error(std::move(diagnostics));
      error.origin_ = origin;
      throw error;
    } catch (const UsageError& u) {
      UsageError error(named(u.what()));
      error.origin_ = origin;
      throw error;
    } catch (const PluginLoadError& p) {
      PluginLoadError error(named(p.what()));
      error.origin_ = origin;
      throw error;
    } catch (const Error& other) {  // RuntimeError, and any other mavex error
      RuntimeError error(named(other.what()));
      error.origin_ = origin;
      throw error;
    }
  } catch (const std::exception& e) {
    if (origin.empty()) throw;
    RuntimeError error(named(std::string("failed: ") + e.what()));
    error.origin_ = origin;
    throw error;
  } catch (...) {
    if (origin.empty()) throw;
    RuntimeError error(named("threw an exception that is not a std::exception"));
    error.origin_ = origin;
    throw error;
  }
}

PluginObject::~PluginObject() = default;

}  // namespace mavex
