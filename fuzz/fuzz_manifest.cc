// survey.toml: the manifest reader, then ingest of the survey it describes, beside a small
// logged record "p.csv" and a chart "c.csv" (the seeds name them).
#include "fuzz/fuzz_common.h"
#include "ingest/ingest.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace trackride;
  static const bool ready = [] {
    std::string logged = "distance,z\n", chart = "distance,roll\n";
    for (int i = 0; i < 128; ++i) {
      logged += std::to_string(0.1 * i) + "," + std::to_string((i * 37) % 11 - 5) + "\n";
      chart += std::to_string(0.3 * i + 0.01 * (i % 3)) + "," + std::to_string(0.01 * ((i * 13) % 7)) + "\n";
    }
    fuzz::Write(fuzz::Scratch() / "p.csv", logged);
    fuzz::Write(fuzz::Scratch() / "c.csv", chart);
    return true;
  }();
  (void)ready;
  fuzz::Write(fuzz::Scratch() / "survey.toml", std::string_view(reinterpret_cast<const char*>(data), size));
  fuzz::ExpectReadOrInputError([] { ingest::IngestSurvey(fuzz::Scratch(), ingest::IngestOptions{}); });
  return 0;
}
