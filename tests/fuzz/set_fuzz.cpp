// Fuzz target: `--set KEY=VALUE` and `--unset KEY` on a real config. The input is one option a
// line: a line starting with '-' is an --unset of the rest, any other an --set.
#include <sstream>

#include "fuzz_target.h"
#include "mavex/sim/experiment.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mavex::Registry& registry = mavex::fuzz::ShippedPlugins();
  std::vector<std::string> overrides, unsets;
  std::istringstream lines(mavex::fuzz::Text(data, size));
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty() && line[0] == '-') {
      unsets.push_back(line.substr(1));
    } else {
      overrides.push_back(line);
    }
  }
  return mavex::fuzz::ParseExpectingUserErrors([&] {
    mavex::CheckExperiment(mavex::ConfigDocument::Load(MAVEX_FUZZ_BASE_CONFIG, overrides, unsets), registry,
                           /*load_plugins=*/false);
  });
}
