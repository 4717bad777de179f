// The CSV reader: the first byte picks the delimiter and a small chunk size (so that lines
// straddle reads), the rest is the file; columns "distance" and "z" are requested.
#include "core/csv.h"
#include "fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace trackride;
  if (size == 0) return 0;
  CsvReadOptions options;
  options.delimiter = ",;\t"[data[0] % 3];
  options.chunk_bytes = (data[0] & 4) ? 4096 : std::size_t{1} << 20;
  options.hash = (data[0] & 8) != 0;
  const auto path = fuzz::Scratch() / "input.csv";
  fuzz::Write(path, std::string_view(reinterpret_cast<const char*>(data + 1), size - 1));
  fuzz::ExpectReadOrInputError([&] { ReadCsvColumns(path, "input.csv", {"distance", "z"}, options); });
  return 0;
}
