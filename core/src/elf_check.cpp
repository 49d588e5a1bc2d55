#include "elf_check.h"

#include <elf.h>
#include <link.h>  // ElfW: this build's ELF class

#include <cstring>
#include <fstream>
#include <vector>

namespace mavex::elf {
namespace fs = std::filesystem;

namespace {

#if defined(__x86_64__)
constexpr int kMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr int kMachine = EM_AARCH64;
#elif defined(__i386__)
constexpr int kMachine = EM_386;
#else
constexpr int kMachine = -1;  // not checked
#endif
constexpr unsigned char kClass = sizeof(void*) == 8 ? ELFCLASS64 : ELFCLASS32;
constexpr unsigned char kData = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__ ? ELFDATA2LSB : ELFDATA2MSB;

bool Read(std::ifstream& in, std::uint64_t offset, void* out, std::size_t bytes) {
  in.clear();
  in.seekg(static_cast<std::streamoff>(offset));
  return static_cast<bool>(in.read(static_cast<char*>(out), static_cast<std::streamsize>(bytes)));
}

}  // namespace

std::string SharedObjectProblem(const fs::path& file) {
  std::error_code ec;
  const std::uint64_t size = fs::file_size(file, ec);
  if (ec) return "cannot be read (" + ec.message() + ")";
  std::ifstream in(file, std::ios::binary);
  ElfW(Ehdr) header{};
  if (!in || !Read(in, 0, &header, sizeof header) || std::memcmp(header.e_ident, ELFMAG, SELFMAG) != 0)
    return "not an ELF file";
  if (header.e_ident[EI_CLASS] != kClass)
    return std::string("an ELF file of another class (") + (header.e_ident[EI_CLASS] == ELFCLASS32 ? "32" : "64") +
           "-bit; this mavex is " + (kClass == ELFCLASS64 ? "64" : "32") + "-bit)";
  if (header.e_ident[EI_DATA] != kData) return "an ELF file of another byte order";
  if (header.e_type != ET_DYN)
    return "an ELF file but not a shared object (e_type " + std::to_string(header.e_type) + ")";
  if (kMachine >= 0 && header.e_machine != kMachine)
    return "a shared object for another machine (e_machine " + std::to_string(header.e_machine) + ", this is " +
           std::to_string(kMachine) + ")";
  // Everything the loader maps must lie in the file.
  std::uint64_t needed = static_cast<std::uint64_t>(header.e_phoff) + header.e_phnum * sizeof(ElfW(Phdr));
  if (header.e_shoff != 0)
    needed = std::max<std::uint64_t>(needed,
                                     header.e_shoff + static_cast<std::uint64_t>(header.e_shnum) * header.e_shentsize);
  if (header.e_phentsize != sizeof(ElfW(Phdr)) || needed > size)
    return "truncated: " + std::to_string(size) + " bytes, its headers need " + std::to_string(needed);
  std::vector<ElfW(Phdr)> segments(header.e_phnum);
  if (!segments.empty() && !Read(in, header.e_phoff, segments.data(), segments.size() * sizeof(ElfW(Phdr))))
    return "cannot be read";
  for (const ElfW(Phdr) & segment : segments) {
    const std::uint64_t end = static_cast<std::uint64_t>(segment.p_offset) + segment.p_filesz;
    if (segment.p_type == PT_LOAD && end > size)
      return "truncated: " + std::to_string(size) + " bytes, its segments need " + std::to_string(end);
  }
  return "";
}

bool IsSystemLibraryFolder(const fs::path& folder) {
  std::error_code ec;
  return fs::exists(folder / "libc.so.6", ec);
}

}  // namespace mavex::elf
