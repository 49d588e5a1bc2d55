#pragma once
// The subcommands of the mavex CLI (DESIGN §4). Each returns the process exit code and throws
// mavex errors, which main() maps to exit codes: ConfigError 2, everything else 3.
#include <filesystem>
#include <string>
#include <vector>

namespace mavex::cli {

struct ConfigArgs {
  std::filesystem::path config;
  std::vector<std::string> overrides;  // --set KEY.PATH=VALUE, in order
};

struct RunArgs {
  ConfigArgs config;
  std::string out_dir;  // --out; empty: output.dir of the config
};
int Run(const RunArgs& args);

struct ValidateArgs {
  ConfigArgs config;
  std::string effective;  // --effective FILE ("-" for stdout); empty: not written
};
int Validate(const ValidateArgs& args);

struct PluginsArgs {
  bool json = false;
  std::vector<std::string> plugin_paths;  // --plugin-path, searched first
};
int Plugins(const PluginsArgs& args);

}  // namespace mavex::cli
