#include "mavex/sim/files.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

#include "mavex/core/errors.h"

namespace mavex::sim {
namespace fs = std::filesystem;

namespace {

std::string Reason(int error) { return std::strerror(error != 0 ? error : EIO); }

[[noreturn]] void Fail(const fs::path& file, int error) {
  throw RuntimeError(file.string() + ": cannot write (" + Reason(error) + ")");
}

// write(2) until every byte is out; the errno of the failure, 0 when all went.
int WriteAll(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : EIO;
    done += static_cast<std::size_t>(n);
  }
  return 0;
}

}  // namespace

void WriteFileAtomically(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) Fail(file, errno);
  int error = WriteAll(fd, text);
  if (error == 0 && ::fsync(fd) != 0) error = errno;
  if (::close(fd) != 0 && error == 0) error = errno;
  std::error_code ec;
  if (error != 0) {
    fs::remove(tmp, ec);
    Fail(file, error);
  }
  fs::rename(tmp, file, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw RuntimeError(file.string() + ": cannot write (" + ec.message() + ")");
  }
}

void FlushChecked(std::ostream& out, const fs::path& file) {
  errno = 0;
  if (!out.flush()) Fail(file, errno);
}

void SyncFile(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) Fail(file, errno);
  // Character devices (a test's /dev/full) cannot be synced and need not be.
  const int error = ::fsync(fd) == 0 || errno == EINVAL ? 0 : errno;
  ::close(fd);
  if (error != 0) Fail(file, error);
}

RunDirLock::RunDirLock(const fs::path& dir) : dir_(dir) {
  std::error_code ec;
  created_ = fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw RuntimeError(dir.string() + ": cannot create the run directory (" + ec.message() + ")");
  const fs::path lock = dir / ".lock";
  fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw RuntimeError(lock.string() + ": cannot create the run directory's lock (" + Reason(errno) + ")");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK)
      throw ConfigError(dir.string() + ": another mavex run is writing this run directory (" + lock.string() +
                        " is locked); choose another --out");
    throw RuntimeError(lock.string() + ": cannot lock the run directory (" + Reason(error) + ")");
  }
}

RunDirLock::~RunDirLock() {
  if (fd_ < 0) return;
  std::error_code ec;
  std::size_t entries = 0;  // .lock alone: nothing was written
  if (created_)
    for (fs::directory_iterator it(dir_, ec), end; !ec && it != end; it.increment(ec)) ++entries;
  const bool untouched = created_ && !ec && entries == 1;
  if (untouched) fs::remove(dir_ / ".lock", ec);
  ::close(fd_);  // closing releases the flock
  if (untouched) fs::remove(dir_, ec);
}

}  // namespace mavex::sim
