// Registers a name that probe_good registers too.
#include "mavex/core/plugin.h"
#include "mavex/core/utility.h"

namespace probe {
class Other final : public mavex::Utility {
 public:
  Other(const mavex::NoParams&, const mavex::Context&) : mavex::Utility(mavex::UtilitySpecs{}) {}

 private:
  mavex::UtilityResult DoEvaluate(const mavex::UtilityRequest&) override { return {}; }
};
void Register(mavex::Registrar& registrar) { registrar.AddUtility<Other, mavex::NoParams>("probe/gain", "again"); }
}  // namespace probe

MAVEX_PLUGIN_LIBRARY(probe::Register)
