// Processed surveys for the report's tests (DIR/1-ingest ... DIR/5-speeds), made by the
// trackride command line as a user makes them:
//   html-road  by trackride process: the Ellington main arterial sample, its road named with
//              markup in it (kRoad), two vehicle classes;
//   twisted    by the single commands (ingest, psd, invert, fit, speeds): direct cross-level and
//              profile records of 300 m with a 40 mm twist ramp at 220 m, over the two-axle
//              car's twist limit.
// CTest makes them once, fresh, before the tests (the fixture reports_processed_surveys runs
// make_processed_surveys); a test binary run by hand makes them if they are not there.
#pragma once

#include <filesystem>
#include <string>

#include "tests/common/trackride_run.h"

namespace trackride::test {

inline constexpr char kRoad[] =
    "Main <script>window.injected = 1</script><b class=\"injected\">arterial</b> & 'road'";

// Makes both surveys under `root` (replacing what is there). Throws std::runtime_error naming
// the command that failed, with its output.
void MakeProcessedSurveys(const std::filesystem::path& root);

// The folder of the processed surveys: TRACKRIDE_REPORTS_FIXTURE, made if it is incomplete.
std::filesystem::path ProcessedSurveys();

using testing::CommandRun;  // tests/common/trackride_run.h: Trackride(args), Slurp(path)
using testing::Slurp;
using testing::Trackride;
// Runs a shell command line (2>&1): exit code and output.
CommandRun Shell(const std::string& command);

void Spit(const std::filesystem::path& p, const std::string& text);

}  // namespace trackride::test
