#pragma once
// The experiment config's role blocks, shared by the document reader (config_document.cpp) and
// the checker (experiment.cpp).
#include <algorithm>
#include <string>
#include <vector>

#include "mavex/core/registry.h"

namespace mavex::experiment_keys {

inline const char* const kTypeKey = "type";

/// The role blocks other than utilities, in file order.
inline const std::vector<Role>& BlockRoles() {
  static const std::vector<Role> roles{Role::kMap, Role::kSensor, Role::kVehicle, Role::kPathPlanner,
                                       Role::kGoalSelector};
  return roles;
}

inline bool IsRoleBlock(const std::string& key) {
  const auto& roles = BlockRoles();
  return std::any_of(roles.begin(), roles.end(), [&](Role role) { return key == ToString(role); });
}

}  // namespace mavex::experiment_keys
