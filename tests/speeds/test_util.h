// Shared helpers of the speeds tests.
#pragma once

#include <filesystem>

#include "speeds/criteria.h"

namespace trackride::speeds::testing {

// The shipped criteria (data/criteria), read once.
inline const CriteriaSet& Criteria() {
  static const CriteriaSet c = LoadCriteria(std::filesystem::path(TRACKRIDE_SOURCE_DIR) / "data" / "criteria");
  return c;
}

}  // namespace trackride::speeds::testing
