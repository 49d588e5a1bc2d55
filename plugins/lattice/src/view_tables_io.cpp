// ViewTables' cache files: written atomically, mapped read-only, checked before use.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <string_view>

#include "mavex/core/errors.h"
#include "mavex/core/params.h"
#include "view_tables.h"
#include "view_tables_detail.h"

namespace mavex::lattice {
using namespace view_tables_detail;
namespace {

// Appends raw bytes; reads them back with bounds checks.
struct Writer {
  std::string bytes;
  template <class T>
  void Put(const T& v) {
    bytes.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T>
  void PutVector(const std::vector<T>& v) {
    Put<std::uint64_t>(v.size());
    bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
};
// A file mapped read-only: its pages are the page cache's, so loading touches no fresh memory
// for the file itself (fresh pages are what a load's time goes into on a new VM: ~3 ms per MB).
class MappedFile {
 public:
  explicit MappedFile(const std::filesystem::path& file) {
    const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return;
    struct stat st {};
    if (::fstat(fd, &st) == 0 && st.st_size > 0) {
      void* p = ::mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
      if (p != MAP_FAILED) {
        data_ = static_cast<const char*>(p);
        size_ = static_cast<std::size_t>(st.st_size);
      }
    } else if (st.st_size == 0) {
      opened_empty_ = true;
    }
    ::close(fd);
  }
  ~MappedFile() {
    if (data_ != nullptr) ::munmap(const_cast<char*>(data_), size_);
  }
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  bool readable() const { return data_ != nullptr || opened_empty_; }
  std::string_view bytes() const { return data_ == nullptr ? std::string_view() : std::string_view(data_, size_); }

 private:
  const char* data_ = nullptr;
  std::size_t size_ = 0;
  bool opened_empty_ = false;
};

struct Reader {
  std::string_view bytes;
  std::size_t at = 0;
  bool ok = true;
  template <class T>
  T Get() {
    T v{};
    if (at + sizeof(T) > bytes.size()) {
      ok = false;
      return v;
    }
    std::memcpy(&v, bytes.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  template <class T>
  void GetVector(std::vector<T>& v, std::uint64_t max_count) {
    const auto n = Get<std::uint64_t>();
    if (!ok || n > max_count || at + n * sizeof(T) > bytes.size()) {
      ok = false;
      return;
    }
    v.resize(n);
    std::memcpy(v.data(), bytes.data() + at, n * sizeof(T));
    at += n * sizeof(T);
  }
};

}  // namespace

std::filesystem::path ViewTables::CacheFile(const ViewSetup& setup, const std::filesystem::path& dir) {
  const std::string key = setup.Key();
  char name[64];
  std::snprintf(name, sizeof(name), "view_tables-%016llx.bin",
                static_cast<unsigned long long>(Fnv1a(key.data(), key.size())));
  return dir / name;
}

void ViewTables::Save(const std::filesystem::path& file) const {
  Writer w;
  w.bytes.append(kMagic, sizeof(kMagic));
  w.Put(kFormat);
  const std::string key = setup_.Key();
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(key.size()));
  w.bytes += key;
  for (const ViewTable& t : tables_) {
    for (int i = 0; i < 3; ++i) w.Put<std::int32_t>(t.lo[i]);
    for (int i = 0; i < 3; ++i) w.Put<std::int32_t>(t.hi[i]);
    w.Put(t.frustum_voxels);
    w.PutVector(t.offset);
    w.PutVector(t.end);
    w.PutVector(t.counted);
    w.PutVector(t.extra_begin);
    w.PutVector(t.extras);
    w.PutVector(t.by_distance);
    w.PutVector(t.faces);
  }
  w.Put(Fnv1a(w.bytes.data(), w.bytes.size()));
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(w.bytes.data(), static_cast<std::streamsize>(w.bytes.size()));
  out.close();
  if (!out) throw RuntimeError("cannot write the lattice view tables to " + file.string());
}

std::optional<ViewTables> ViewTables::Load(const std::filesystem::path& file, const ViewSetup& setup,
                                           std::string* why) {
  const auto start = std::chrono::steady_clock::now();
  const MappedFile mapped(file);
  if (!mapped.readable()) {
    *why = "cannot be read";
    return std::nullopt;
  }
  const std::string_view bytes = mapped.bytes();
  if (bytes.size() < sizeof(kMagic) + 16 || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0) {
    *why = "is not a mavex view-table file";
    return std::nullopt;
  }
  std::uint64_t stored = 0;
  std::memcpy(&stored, bytes.data() + bytes.size() - sizeof(stored), sizeof(stored));
  if (Fnv1a(bytes.data(), bytes.size() - sizeof(stored)) != stored) {
    *why = "is truncated or corrupt (checksum mismatch)";
    return std::nullopt;
  }
  Reader r{bytes, sizeof(kMagic)};
  if (r.Get<std::uint32_t>() != kFormat) {
    *why = "has another format version";
    return std::nullopt;
  }
  const auto key_size = r.Get<std::uint32_t>();
  if (!r.ok || r.at + key_size > bytes.size() || bytes.compare(r.at, key_size, setup.Key()) != 0) {
    *why = "was built from other parameters";
    return std::nullopt;
  }
  r.at += key_size;
  ViewTables out;
  out.setup_ = setup;
  const std::uint64_t max_count = bytes.size();
  for (ViewTable& t : out.tables_) {
    for (int i = 0; i < 3; ++i) t.lo[i] = r.Get<std::int32_t>();
    for (int i = 0; i < 3; ++i) t.hi[i] = r.Get<std::int32_t>();
    t.frustum_voxels = r.Get<std::int32_t>();
    r.GetVector(t.offset, max_count);
    r.GetVector(t.end, max_count);
    r.GetVector(t.counted, max_count);
    r.GetVector(t.extra_begin, max_count);
    r.GetVector(t.extras, max_count);
    r.GetVector(t.by_distance, max_count);
    r.GetVector(t.faces, max_count);
    const std::size_t n = t.offset.size();
    bool valid = r.ok && t.end.size() == n && t.counted.size() == n && t.extra_begin.size() == n + 1 &&
                 (t.lo.array() <= t.hi.array()).all() && t.extra_begin.front() == 0 &&
                 t.extra_begin.back() == static_cast<std::int32_t>(t.extras.size());
    for (std::size_t i = 0; valid && i < n; ++i) valid = t.extra_begin[i] <= t.extra_begin[i + 1];
    for (std::size_t i = 0; valid && i < t.extras.size(); ++i) {
      for (int a = 0; a < 3 && valid; ++a) valid = t.extras[i][a] >= t.lo[a] && t.extras[i][a] <= t.hi[a];
    }
    for (std::size_t i = 0; valid && i < n; ++i) {
      valid = t.end[i] > static_cast<std::int32_t>(i) && t.end[i] <= static_cast<std::int32_t>(n);
      for (int a = 0; a < 3 && valid; ++a) valid = t.offset[i][a] >= t.lo[a] && t.offset[i][a] <= t.hi[a];
    }
    for (std::size_t i = 0; valid && i < t.by_distance.size(); ++i)
      valid = t.by_distance[i] >= 0 && t.by_distance[i] < static_cast<std::int32_t>(n);
    for (std::size_t i = 0; valid && i < t.faces.size(); ++i)
      valid = t.faces[i].node >= 0 && t.faces[i].node < static_cast<std::int32_t>(n) && t.faces[i].face < 6;
    if (!valid) {
      *why = "holds inconsistent tables";
      return std::nullopt;
    }
  }
  if (r.at + sizeof(stored) != bytes.size()) {
    *why = "has trailing bytes";
    return std::nullopt;
  }
  out.Derive();
  out.load_ms = MsSince(start);
  return out;
}

ViewTables ViewTables::LoadOrBuild(const ViewSetup& setup, const std::filesystem::path& dir,
                                   const std::function<void(LogLevel, const std::string&)>& log) {
  if (dir.empty()) return Build(setup);
  const std::filesystem::path file = CacheFile(setup, dir);
  std::error_code ec;
  if (std::filesystem::exists(file, ec)) {
    std::string why;
    if (std::optional<ViewTables> loaded = Load(file, setup, &why)) {
      log(LogLevel::kInfo, "lattice view tables: loaded " + file.string() + " in " +
                               FormatNumber(std::round(loaded->load_ms) / 1000.0) + " s");
      return std::move(*loaded);
    }
    log(LogLevel::kWarning, "lattice view tables: " + file.string() + " " + why + "; rebuilding them");
  }
  ViewTables built = Build(setup);
  const std::string how = "lattice view tables: built in " + FormatNumber(std::round(built.build_ms) / 1000.0) +
                          " s (" + std::to_string(built.Bytes() >> 20) + " MiB)";
  std::filesystem::create_directories(dir, ec);
  const std::filesystem::path tmp = file.string() + ".tmp" + std::to_string(::getpid());
  try {
    built.Save(tmp);
    std::filesystem::rename(tmp, file);
    log(LogLevel::kInfo, how + ", cached in " + file.string());
  } catch (const std::exception& e) {
    std::filesystem::remove(tmp, ec);
    log(LogLevel::kWarning, how + "; not cached (" + e.what() + ")");
  }
  return built;
}

}  // namespace mavex::lattice
