// Streaming reader for the numeric CSV files of survey runs and trackride artefacts.
//
// The format (docs/formats.md): a header row naming the columns, then one row per line;
// fields separated by a delimiter (',' by default) and trimmed of spaces and tabs; lines
// whose first character is '#' and blank lines are ignored; a UTF-8 byte-order mark and
// CRLF line ends are accepted. An empty field or "NA" is a missing value; "nan" and "inf"
// are errors (a survey value must be finite or missing).
#pragma once

#include <cstdint>
#include <filesystem>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace trackride {

struct CsvReadOptions {
  char delimiter = ',';
  std::size_t chunk_bytes = std::size_t{1} << 20;  // read size; bounds the buffer memory
  bool hash = true;                                 // compute the SHA-256 of the bytes read
};

// The requested columns of a CSV file, as doubles (a missing value is a quiet NaN; test
// with IsMissing). Memory: the doubles, plus a few bytes per comment or blank line.
struct CsvColumns {
  std::vector<std::string> names;           // the requested column names, in request order
  std::vector<int> field_index;             // 1-based field index of each in the file
  std::vector<std::vector<double>> values;  // values[c][row]
  std::int64_t header_line = 0;             // 1-based line of the header row
  std::string sha256;                       // of the file's bytes (empty if not hashed)
  std::uint64_t bytes = 0;                  // file size

  std::size_t rows() const { return values.empty() ? 0 : values.front().size(); }
  // 1-based line number of data row `row` (0-based), for error messages.
  std::int64_t LineOfRow(std::size_t row) const;

  // (first row, its line) at the start and after every skipped line; LineOfRow searches it.
  std::vector<std::pair<std::size_t, std::int64_t>> line_runs;
};

inline bool IsMissing(double v) { return v != v; }
inline constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

// Reads `columns` (by header name) from `path`. `display_name` is how messages name the
// file. Throws InputError naming file, line, column and what was expected for: an
// unreadable or empty file, no header, a requested column missing or repeated in the
// header, a row with the wrong number of fields, a field that is not a finite number or
// missing, and a file with no data rows.
CsvColumns ReadCsvColumns(const std::filesystem::path& path, const std::string& display_name,
                          const std::vector<std::string>& columns,
                          const CsvReadOptions& options = {});

}  // namespace trackride
