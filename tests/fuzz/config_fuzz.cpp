// Fuzz target: an experiment config (DESIGN §3) as `mavex validate` reads it, without loading
// the plugin folders the input names (the shipped plugins are loaded once).
#include "fuzz_target.h"
#include "mavex/sim/experiment.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mavex::Registry& registry = mavex::fuzz::ShippedPlugins();
  return mavex::fuzz::ParseExpectingUserErrors([&] {
    const mavex::Experiment experiment =
        mavex::CheckExperiment(mavex::ConfigDocument::Parse(mavex::fuzz::Text(data, size), "fuzz.yaml"), registry,
                               /*load_plugins=*/false);
    (void)experiment.EffectiveYaml(registry);
  });
}
