// A well-formed plugin library: a utility with parameters and references, plugins whose
// factories throw (a std::exception, a mavex error, an error type of its own, an int), and one
// whose work call throws.
#include <stdexcept>

#include "mavex/core/errors.h"
#include "mavex/core/plugin.h"
#include "mavex/core/utility.h"

namespace probe {

struct GainConfig {
  double gain = 2.0;
  mavex::UtilityRef base{""};
  template <class V>
  void Visit(V& v) {
    v("gain", gain, "value returned per metre of height").Positive();
    v("base", base, "another utility to add (empty: none)");
  }
};

// Value = gain * view height (+ the base utility's value), to check it is really this code.
class GainUtility final : public mavex::Utility {
 public:
  GainUtility(const GainConfig& config, const mavex::Context& context)
      : mavex::Utility(mavex::UtilitySpecs{"probe", false, false}),
        gain_(config.gain),
        base_(config.base.name.empty() ? nullptr : &context.utility(config.base.name)) {}

 private:
  mavex::UtilityResult DoEvaluate(const mavex::UtilityRequest& request) override {
    double value = gain_ * request.view_W.position_W.z();
    if (base_) value += base_->Evaluate(request).value;
    return {value, request.view_W.yaw_rad, {}};
  }
  double gain_;
  mavex::Utility* base_;
};

// An error type defined in the plugin: the host must catch it by its mavex base.
class ProbeError final : public mavex::RuntimeError {
 public:
  ProbeError() : mavex::RuntimeError("probe error from the plugin") {}
};

template <int kind>
class Throwing final : public mavex::Utility {
 public:
  Throwing(const mavex::NoParams&, const mavex::Context&) : mavex::Utility(mavex::UtilitySpecs{}) {
    if constexpr (kind == 0) throw std::runtime_error("factory failed");
    if constexpr (kind == 1) throw mavex::ConfigError("probe/throws_config: bad setting");
    if constexpr (kind == 2) throw ProbeError();
    if constexpr (kind == 3) throw 42;
  }

 private:
  mavex::UtilityResult DoEvaluate(const mavex::UtilityRequest&) override {
    if constexpr (kind == 4) throw std::out_of_range("evaluation failed");
    return {};
  }
};

void Register(mavex::Registrar& registrar) {
  registrar.AddUtility<GainUtility, GainConfig>("probe/gain", "gain times height");
  registrar.AddUtility<Throwing<0>, mavex::NoParams>("probe/throws_std", "factory throws std::runtime_error");
  registrar.AddUtility<Throwing<1>, mavex::NoParams>("probe/throws_config", "factory throws mavex::ConfigError");
  registrar.AddUtility<Throwing<2>, mavex::NoParams>("probe/throws_derived", "factory throws a plugin-defined error");
  registrar.AddUtility<Throwing<3>, mavex::NoParams>("probe/throws_int", "factory throws an int");
  registrar.AddUtility<Throwing<4>, mavex::NoParams>("probe/throws_in_evaluate", "Evaluate throws std::out_of_range");
}

}  // namespace probe

MAVEX_PLUGIN_LIBRARY(probe::Register)
