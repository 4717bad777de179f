// The stage index, index.json, of any stage.
#include "core/channel_io.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace trackride;
  fuzz::Write(fuzz::Scratch() / "index.json", std::string_view(reinterpret_cast<const char*>(data), size));
  fuzz::ExpectReadOrInputError([] { ReadStageIndex(fuzz::Scratch(), ""); });
  return 0;
}
