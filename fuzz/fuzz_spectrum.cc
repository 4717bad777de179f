// The spectrum artefact: "<json>\n--8<--\n<csv>", written as ch.psd.json and ch.psd.csv.
#include "core/spectrum_io.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace trackride;
  const auto parts = fuzz::Parts(data, size, 2);
  fuzz::Write(fuzz::Scratch() / "ch.psd.json", parts[0]);
  fuzz::Write(fuzz::Scratch() / "ch.psd.csv", parts[1]);
  fuzz::ExpectReadOrInputError([] { ReadSpectrumArtefact(fuzz::Scratch() / "ch.psd.json"); });
  return 0;
}
