// docs/validation.md: the vehicle models against the thesis's tables (vehicle_response), then
// the permissible speeds against the thesis's statements and figures (§4.2.5, §6.4, §7.4,
// §8.5-8.6, §9.7). Deterministic text, written by `trackride modes --validation`.
#pragma once

#include <string>

namespace trackride::pipeline {

std::string ValidationMarkdown();

}  // namespace trackride::pipeline
