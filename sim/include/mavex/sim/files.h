#pragma once
// Files a run, a sweep or a page writes, and the run directory's lock. Nothing is trusted unless
// it was written whole: every write is checked, and a failure (a full or vanished disk) is an
// error naming the file, never a silently shorter file.
#include <filesystem>
#include <ostream>
#include <string>

namespace mavex::sim {

/// Writes `text` to FILE.tmp, syncs it to the disk and renames it onto `file`, so a reader never
/// sees half of it, even after a crash. Throws RuntimeError naming `file` and the system's reason
/// when it cannot (FILE.tmp is removed then).
void WriteFileAtomically(const std::filesystem::path& file, const std::string& text);

/// Flushes `out` and throws RuntimeError "FILE: cannot write (REASON)" when it or an earlier write
/// failed.
void FlushChecked(std::ostream& out, const std::filesystem::path& file);

/// Syncs a written file's data to the disk (fsync); throws RuntimeError naming it when it cannot.
void SyncFile(const std::filesystem::path& file);

/// An exclusive lock of a run directory (flock of DIR/.lock), held while a run writes it, so two
/// runs never interleave their rows. Released when destroyed, also when the process dies; a
/// directory the lock created and nothing else wrote to (a config error) is removed with it.
class RunDirLock {
 public:
  /// Creates `dir` if missing and locks it. Throws ConfigError (exit 2) naming the directory when
  /// another process holds the lock, RuntimeError when it cannot be created.
  explicit RunDirLock(const std::filesystem::path& dir);
  ~RunDirLock();
  RunDirLock(const RunDirLock&) = delete;
  RunDirLock& operator=(const RunDirLock&) = delete;

 private:
  std::filesystem::path dir_;
  bool created_ = false;
  int fd_ = -1;
};

}  // namespace mavex::sim
