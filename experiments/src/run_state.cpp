// A run directory's state as a sweep and a report read it: its summary's termination, and
// whether its row files hold what the summary vouches for.
#include <algorithm>
#include <fstream>

#include "mavex/experiments/sweep.h"

namespace mavex::experiments {
namespace fs = std::filesystem;

RunState StateOf(const fs::path& run_dir) {
  std::ifstream in(run_dir / "summary.json");
  if (!in) return RunState::kMissing;
  const nlohmann::json summary = nlohmann::json::parse(in, nullptr, false);
  if (summary.is_discarded() || !summary.is_object() || !summary.contains("termination") ||
      !summary["termination"].is_string()) {
    return RunState::kUnreadable;
  }
  const std::string termination = summary["termination"];
  if (termination == "interrupted") return RunState::kInterrupted;
  if (termination == "error") return RunState::kFailed;
  if (termination == "no_frontiers" || termination == "time_limit" || termination == "stuck")
    return FilesDisagree(run_dir, summary).empty() ? RunState::kComplete : RunState::kInconsistent;
  return RunState::kUnreadable;
}

std::string FilesDisagree(const fs::path& run_dir, const nlohmann::json& summary) {
  if (!summary.contains("files")) return "";
  const nlohmann::json& files = summary["files"];
  if (!files.is_object()) return "summary.json: `files` is not an object";
  for (const auto& [name, record] : files.items()) {
    if (!record.is_object() || !record.contains("rows") || !record.contains("bytes") ||
        !record["rows"].is_number_integer() || !record["bytes"].is_number_integer())
      return "summary.json: `files." + name + "` needs integer rows and bytes";
    std::ifstream in(run_dir / name, std::ios::binary);
    if (!in) return name + " is missing";
    std::int64_t bytes = 0, lines = 0;
    char buffer[1 << 16];
    while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
      bytes += in.gcount();
      lines += std::count(buffer, buffer + in.gcount(), '\n');
    }
    const std::int64_t rows = record["rows"], expected_bytes = record["bytes"];
    if (bytes != expected_bytes || lines != rows + 1)
      return name + " holds " + std::to_string(lines - 1) + " rows in " + std::to_string(bytes) +
             " bytes; summary.json vouches for " + std::to_string(rows) + " in " + std::to_string(expected_bytes);
  }
  return "";
}

const char* ToString(RunState state) {
  switch (state) {
    case RunState::kMissing:
      return "missing";
    case RunState::kUnreadable:
      return "unreadable";
    case RunState::kInterrupted:
      return "interrupted";
    case RunState::kFailed:
      return "failed";
    case RunState::kInconsistent:
      return "inconsistent (its files disagree with summary.json)";
    case RunState::kComplete:
      return "complete";
  }
  return "?";
}

}  // namespace mavex::experiments
