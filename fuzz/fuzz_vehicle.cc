// A vehicle file: read, assembled into eq 2.33 and its modes solved (the residual check).
#include "fuzz/fuzz_common.h"
#include "vehicle_response/response.h"
#include "vehicle_response/vehicle.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace trackride::vehicle_response;
  const std::string text(reinterpret_cast<const char*>(data), size);
  trackride::fuzz::ExpectReadOrInputError([&] {
    const LinearSystem s = Assemble(ParseVehicleToml(text, "vehicle.toml"));
    ComputeModes(s, s.SpeedDependent() ? std::optional<double>(10.0) : std::nullopt);
  });
  return 0;
}
