#pragma once
// What the loader checks of a plugin file before dlopen: that it is a whole ELF shared object of
// this machine. A truncated library would otherwise be mapped and crash the process (SIGBUS) the
// first time a page past its end is touched, whatever command was run.
#include <filesystem>
#include <string>

namespace mavex::elf {

/// Why `file` cannot be a shared library of this machine ("" when it can): not ELF, another
/// class, byte order or machine, not a shared object, or shorter than its headers and segments
/// say (truncated).
std::string SharedObjectProblem(const std::filesystem::path& file);

/// Whether `folder` is a system library folder (it holds the C library): not a plugin folder,
/// whose every library would be loaded and its constructors run.
bool IsSystemLibraryFolder(const std::filesystem::path& folder);

}  // namespace mavex::elf
