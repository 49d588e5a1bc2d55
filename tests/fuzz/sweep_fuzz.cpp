// Fuzz target: a sweep file (docs/experiments.md), read and expanded into its runs.
#include "fuzz_target.h"
#include "mavex/experiments/sweep.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = mavex::fuzz::WriteInput(data, size, "sweep.yaml");
  return mavex::fuzz::ParseExpectingUserErrors([&] {
    const mavex::experiments::Sweep sweep = mavex::experiments::LoadSweep(file);
    (void)mavex::experiments::Expand(sweep, mavex::fuzz::Folder() / "out");
  });
}
