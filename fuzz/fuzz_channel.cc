// The channel artefact: "<json>\n--8<--\n<csv>", written as ch.json and the CSV it names
// ("ch.csv" in the seeds).
#include "core/channel_io.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace trackride;
  const auto parts = fuzz::Parts(data, size, 2);
  fuzz::Write(fuzz::Scratch() / "ch.json", parts[0]);
  fuzz::Write(fuzz::Scratch() / "ch.csv", parts[1]);
  fuzz::ExpectReadOrInputError([] { ReadChannelArtefact(fuzz::Scratch() / "ch.json"); });
  return 0;
}
