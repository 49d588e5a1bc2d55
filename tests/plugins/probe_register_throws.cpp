// A registration function that throws after adding a plugin: nothing of it may be registered.
#include <stdexcept>

#include "mavex/core/plugin.h"
#include "mavex/core/utility.h"

namespace probe {
class Half final : public mavex::Utility {
 public:
  Half(const mavex::NoParams&, const mavex::Context&) : mavex::Utility(mavex::UtilitySpecs{}) {}

 private:
  mavex::UtilityResult DoEvaluate(const mavex::UtilityRequest&) override { return {}; }
};
void Register(mavex::Registrar& registrar) {
  registrar.AddUtility<Half, mavex::NoParams>("probe/half", "registered before the throw");
  throw std::runtime_error("cannot find my data files");
}
}  // namespace probe

MAVEX_PLUGIN_LIBRARY(probe::Register)
