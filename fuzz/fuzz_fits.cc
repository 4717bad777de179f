// The fit artefact: "<fits.json>\n--8<--\n<residuals.csv>".
#include "core/roughness.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace trackride;
  const auto parts = fuzz::Parts(data, size, 2);
  fuzz::Write(fuzz::Scratch() / "fits.json", parts[0]);
  fuzz::Write(fuzz::Scratch() / "residuals.csv", parts[1]);
  fuzz::ExpectReadOrInputError([] { ReadFitsArtefact(fuzz::Scratch() / "fits.json"); });
  return 0;
}
