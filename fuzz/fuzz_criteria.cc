// The criteria files: the first byte picks which of the three the rest replaces, the other two
// are the shipped ones.
#include "fuzz/fuzz_common.h"
#include "speeds/criteria.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace trackride;
  namespace fs = std::filesystem;
  static const char* const kFiles[] = {"iso2631_fdp.toml", "derailment.toml", "kinematic.toml"};
  if (size == 0) return 0;
  const fs::path dir = fuzz::Scratch() / "criteria";
  static const bool ready = [&] {
    fs::create_directories(dir);
    return true;
  }();
  (void)ready;
  for (const char* f : kFiles) {
    fs::copy_file(fs::path(TRACKRIDE_SOURCE_DIR) / "data" / "criteria" / f, dir / f,
                  fs::copy_options::overwrite_existing);
  }
  fuzz::Write(dir / kFiles[data[0] % 3], std::string_view(reinterpret_cast<const char*>(data + 1), size - 1));
  fuzz::ExpectReadOrInputError([&] { speeds::LoadCriteria(dir); });
  return 0;
}
