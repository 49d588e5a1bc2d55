#pragma once
// Files a run, a sweep or a page writes whole.
#include <filesystem>
#include <string>

namespace mavex::sim {

/// Writes `text` to FILE.tmp and renames it onto `file`, so a reader never sees half of it.
/// Throws RuntimeError naming `file` when it cannot.
void WriteFileAtomically(const std::filesystem::path& file, const std::string& text);

}  // namespace mavex::sim
