#include "mavex/sim/files.h"

#include <fstream>
#include <system_error>

#include "mavex/core/errors.h"

namespace mavex::sim {

void WriteFileAtomically(const std::filesystem::path& file, const std::string& text) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!(out << text) || !out.flush()) throw RuntimeError(file.string() + ": cannot write");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw RuntimeError(file.string() + ": cannot write (" + ec.message() + ")");
}

}  // namespace mavex::sim
