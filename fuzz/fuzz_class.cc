// A vehicle class file, against the shipped ride criteria.
#include "fuzz/fuzz_common.h"
#include "speeds/criteria.h"
#include "speeds/vehicle_class.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace trackride;
  static const speeds::CriteriaSet criteria =
      speeds::LoadCriteria(std::filesystem::path(TRACKRIDE_SOURCE_DIR) / "data" / "criteria");
  const auto path = fuzz::Scratch() / "class.toml";
  fuzz::Write(path, std::string_view(reinterpret_cast<const char*>(data), size));
  fuzz::ExpectReadOrInputError([&] { speeds::LoadClassFile(path, "class.toml", criteria.ride); });
  return 0;
}
