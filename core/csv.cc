#include "core/csv.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <semaphore>
#include <string_view>
#include <thread>

#include "core/artefact.h"
#include "core/error.h"
#include "core/huge_pages.h"

namespace trackride {
namespace {

constexpr std::size_t kMaxLineBytes = std::size_t{1} << 24;  // 16 MiB: no survey row is longer
// The columns grow by this many rows at a time (within the reserved capacity), so that the
// fast path can store through raw pointers with one bound test per row.
constexpr std::size_t kBlockRows = std::size_t{1} << 16;
// At most this many rows are reserved from a file's size before they are seen: a sparse or
// padded file's size says nothing of its rows, and growth by kBlockRows handles the rest.
constexpr std::size_t kMaxReserveRows = std::size_t{1} << 24;
// At most this many data rows (1 GiB of doubles per column): far beyond any survey record.
constexpr std::size_t kMaxRows = std::size_t{1} << 27;

std::string_view Trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t')) --e;
  if (e - b >= 2 && s[b] == '"' && s[e - 1] == '"') {
    ++b;
    --e;
  }
  return s.substr(b, e - b);
}

std::string Printable(std::string_view s) {
  std::string out;
  for (char c : s.substr(0, 40)) out += (static_cast<unsigned char>(c) < 0x20) ? '?' : c;
  if (s.size() > 40) out += "...";
  return out;
}

constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                               1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

inline bool IsDigit(char c) { return static_cast<unsigned char>(c - '0') < 10; }

// m = m * 10^k + the k digits at p; returns their end. The digit is tested unsigned after
// subtracting '0' (one compare), which also keeps the loop to a few instructions per digit.
inline const char* DigitsInto(const char* p, std::uint64_t& m) {
  for (unsigned d; (d = static_cast<unsigned char>(*p) - unsigned{'0'}) < 10; ++p) m = m * 10 + d;
  return p;
}

inline const char* SkipBlanks(const char* p) {
  while (*p == ' ' || *p == '\t') ++p;
  return p;
}

// Clinger's fast path (W. D. Clinger, "How to read floating point numbers accurately",
// PLDI 1990): a decimal m * 10^e with m <= 2^53 and |e| <= 22 converts exactly by one
// correctly rounded multiplication or division, so the result is the one std::from_chars
// gives. Returns the end of the number, or nullptr outside the fast path (over 19 digits, a
// large exponent, no digits), where the caller falls back to std::from_chars. The text
// must be followed by a non-digit (each line of a chunk ends in '\n'). Measured against
// fast_float 3.9, libstdc++ 12's from_chars and an 8-byte SWAR digit step on survey-style
// numbers, this is the fastest (bench/csv_read/README.md).
inline const char* ParseFastDecimal(const char* p, double& out) {
  const bool negative = *p == '-';
  p += negative | (*p == '+');  // no branch: the sign of logged values is random
  std::uint64_t m = 0;
  const char* const int_begin = p;
  p = DigitsInto(p, m);
  int digits = static_cast<int>(p - int_begin);
  int exponent = 0;
  if (*p == '.') {
    const char* const frac_begin = p + 1;
    p = DigitsInto(frac_begin, m);
    exponent = -static_cast<int>(p - frac_begin);
    digits -= exponent;
  }
  if (digits == 0 || digits > 19) return nullptr;  // 19 digits cannot overflow 64 bits
  if (*p == 'e' || *p == 'E') [[unlikely]] {
    ++p;
    const bool negative_exp = *p == '-';
    if (negative_exp || *p == '+') ++p;
    int e = 0, e_digits = 0;
    for (; IsDigit(*p) && e_digits < 4; ++p, ++e_digits) e = e * 10 + (*p - '0');
    if (e_digits == 0 || IsDigit(*p)) return nullptr;
    exponent += negative_exp ? -e : e;
  }
  if (m > (std::uint64_t{1} << 53) || exponent < -22 || exponent > 22) return nullptr;
  const double v = exponent < 0 ? static_cast<double>(m) / kPow10[-exponent]
                                : static_cast<double>(m) * kPow10[exponent];
  out = std::bit_cast<double>(std::bit_cast<std::uint64_t>(v) | (std::uint64_t{negative} << 63));
  return p;
}

// Touching fresh memory one 4 KiB page at a time costs more than the parsing: a page fault
// per 512 doubles, which on the 2-core benchmark machine (a VM) took 0.4-0.5 s for 160 MB of
// doubles, against 0.02-0.1 s in 2 MiB pages (bench/csv_read/README.md).
void AdviseHugePagesForColumns(const std::vector<std::vector<double>>& values) {
  for (const std::vector<double>& col : values) AdviseHugePages(col);
}

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// Hashes each chunk on a second thread while the chunk is parsed, so that the SHA-256 that
// provenance needs costs CPU time but little wall time. Start() hands over a chunk, which
// must stay unchanged until Wait() returns; the destructor waits for a chunk in flight (as
// when the parser throws) before the buffer can go.
class BackgroundHash {
 public:
  BackgroundHash() : worker_([this] { Work(); }) {}
  ~BackgroundHash() {
    Wait();
    stop_ = true;
    go_.release();
    worker_.join();
  }
  BackgroundHash(const BackgroundHash&) = delete;
  BackgroundHash& operator=(const BackgroundHash&) = delete;

  void Start(const char* data, std::size_t size) {
    data_ = data;
    size_ = size;
    busy_ = true;
    go_.release();
  }
  void Wait() {
    if (busy_) done_.acquire();
    busy_ = false;
  }
  std::string HexDigest() {
    Wait();
    return sha_.HexDigest();
  }

 private:
  void Work() {
    while (true) {
      go_.acquire();  // the semaphores order data_, size_, stop_ and the hash state
      if (stop_) return;
      sha_.Update(data_, size_);
      done_.release();
    }
  }

  Sha256 sha_;
  const char* data_ = nullptr;
  std::size_t size_ = 0;
  bool stop_ = false;
  bool busy_ = false;  // used by the reading thread only
  std::binary_semaphore go_{0}, done_{0};
  std::thread worker_;  // last: starts once the rest is built
};

class Parser {
 public:
  Parser(const std::string& display_name, const std::vector<std::string>& columns,
         const CsvReadOptions& options, CsvColumns& out)
      : name_(display_name), requested_(columns), options_(options), out_(out) {}

  // Handles one line without its '\n' (and '\r', removed by the caller).
  void Line(std::string_view line) {
    ++line_no_;
    if (line_no_ == 1 && line.substr(0, 3) == "\xEF\xBB\xBF") line.remove_prefix(3);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty() || line.front() == '#' ||
        ((line.front() == ' ' || line.front() == '\t') && Trim(line).empty())) {
      skipped_ = true;
      return;
    }
    if (out_.header_line == 0) {
      Header(line);
      return;
    }
    Row(line);
  }

  void Finish() {
    if (out_.header_line == 0) {
      throw InputError({.file = name_},
                       line_no_ == 0 ? "expected a CSV file with a header row, found an empty file"
                                     : "expected a header row naming the columns, found only "
                                       "comments and blank lines");
    }
    for (auto& col : out_.values) col.resize(rows_);  // drop the unused end of the last block
    if (rows_ == 0) {
      throw InputError({.file = name_, .line = out_.header_line},
                       "expected at least one data row after the header");
    }
  }

  std::int64_t line_no() const { return line_no_; }
  bool has_header() const { return out_.header_line != 0; }
  std::size_t rows() const { return rows_; }

  // Sizes the columns' capacity once, so that a large file is not copied by vector growth.
  void Reserve(std::size_t rows) {
    for (std::size_t c = 0; c < out_.values.size(); ++c) {
      out_.values[c].reserve(rows);
      dst_[c] = out_.values[c].data();
    }
    AdviseHugePagesForColumns(out_.values);
  }

  // Parses rows from `p` while they take the fast path; returns where it stopped: `end`, or
  // the start of a line for Line(). [p, end) holds whole lines.
  const char* FastRows(const char* p, const char* end) {
    while (p < end) {
      const char first = *p;
      if (first == '#' || first == '\n' || first == '\r') return p;
      const char* next = FastRow(p);
      if (next == nullptr) return p;
      p = next;
    }
    return p;
  }

 private:

  // The common case, a row of plain numbers, in one pass over `p`, which holds whole lines:
  // the row's '\n' is there to stop every scan. Values go straight into the columns; a row
  // counts only once it has all parsed.
  // Returns the start of the next line, or nullptr (no row stored) when the row needs the
  // general path: a missing value, quotes, an error, an unusual number.
  const char* FastRow(const char* p) {
    if (rows_ == room_) [[unlikely]] Grow();
    const char delimiter = options_.delimiter;
    for (std::size_t f = 0;; ++f) {
      // One test for the common case: a number starts above ' ', blanks and '\n' do not.
      if (static_cast<unsigned char>(*p) <= ' ') p = SkipBlanks(p);
      const int slot = slot_of_field_[f];
      if (slot >= 0) {
        p = ParseFastDecimal(p, dst_[slot][rows_]);
        if (p == nullptr) return nullptr;
        if (static_cast<unsigned char>(*p) <= ' ' && *p != '\n') p = SkipBlanks(p);
      } else {
        while (*p != delimiter && *p != '\n') ++p;
      }
      if (f + 1 == n_fields_) break;
      if (*p != delimiter) return nullptr;
      ++p;
    }
    if (*p == '\r') ++p;
    if (*p != '\n') return nullptr;
    ++line_no_;
    if (skipped_) {
      out_.line_runs.emplace_back(rows_, line_no_);
      skipped_ = false;
    }
    ++rows_;
    return p + 1;
  }

 private:
  void Header(std::string_view line) {
    out_.header_line = line_no_;
    std::vector<std::string> fields;
    std::size_t pos = 0;
    while (true) {
      const std::size_t end = line.find(options_.delimiter, pos);
      fields.emplace_back(Trim(line.substr(pos, end == std::string_view::npos ? end : end - pos)));
      if (end == std::string_view::npos) break;
      pos = end + 1;
    }
    n_fields_ = fields.size();
    dst_.assign(requested_.size(), nullptr);
    std::string all;
    for (const std::string& f : fields) all += (all.empty() ? "" : ", ") + f;
    slot_of_field_.assign(n_fields_, -1);
    for (std::size_t c = 0; c < requested_.size(); ++c) {
      const auto hits = std::count(fields.begin(), fields.end(), requested_[c]);
      if (hits == 0) {
        throw InputError({.file = name_, .line = line_no_, .field = "column \"" + requested_[c] + "\""},
                         "expected this column in the header; the header has: " + all + DelimiterHint(line));
      }
      if (hits > 1) {
        throw InputError({.file = name_, .line = line_no_, .field = "column \"" + requested_[c] + "\""},
                         "expected one column of this name, found " + std::to_string(hits));
      }
      const auto idx = std::find(fields.begin(), fields.end(), requested_[c]) - fields.begin();
      slot_of_field_[idx] = static_cast<int>(c);
      out_.field_index[c] = static_cast<int>(idx) + 1;
    }
    skipped_ = true;
  }

  // A header that holds another common delimiter than the one in use names the key to set.
  std::string DelimiterHint(std::string_view line) const {
    if (options_.delimiter != ',') return "";
    const bool semicolon = line.find(';') != std::string_view::npos;
    const bool tab = line.find('\t') != std::string_view::npos;
    if (!semicolon && !tab) return "";
    const char* const found = semicolon ? "\";\"" : "a tab";
    const char* const value = semicolon ? "\";\"" : "\"\\t\"";
    return std::string(" (the header contains ") + found + ", not the delimiter \",\": if the file is separated by " +
           found + ", set delimiter = " + value + " in its [[channel]] of survey.toml)";
  }

  void Row(std::string_view line) {
    if (rows_ == room_) Grow();
    if (skipped_) {
      out_.line_runs.emplace_back(rows_, line_no_);
      skipped_ = false;
    }
    std::size_t field = 0, pos = 0;
    const char* data = line.data();
    const std::size_t n = line.size();
    while (true) {
      const void* hit = std::memchr(data + pos, options_.delimiter, n - pos);
      const std::size_t end = hit ? static_cast<const char*>(hit) - data : n;
      if (field < n_fields_ && slot_of_field_[field] >= 0) {
        Value(slot_of_field_[field], static_cast<int>(field), line.substr(pos, end - pos));
      }
      ++field;
      if (!hit) break;
      pos = end + 1;
    }
    if (field != n_fields_) {
      throw InputError({.file = name_, .line = line_no_},
                       "malformed row: expected " + std::to_string(n_fields_) +
                           " fields as in the header, found " + std::to_string(field));
    }
    ++rows_;
  }

  // Makes room for kBlockRows more rows, without passing the reserved capacity (no copy).
  void Grow() {
    if (room_ >= kMaxRows) {
      throw InputError({.file = name_, .line = line_no_ + 1},
                       "expected at most " + std::to_string(kMaxRows) + " data rows (is this a survey record?)");
    }
    // A row takes at least two bytes (a value and '\n'; blank lines are skipped), so a small
    // file's first block need not be a whole kBlockRows: zeroing it would cost more than the parse.
    const std::size_t block = room_ == 0 ? std::min<std::uint64_t>(kBlockRows, out_.bytes / 2 + 2) : kBlockRows;
    std::size_t want = room_ + block;
    const std::size_t capacity = out_.values.empty() ? 0 : out_.values.front().capacity();
    if (room_ < capacity && want > capacity) want = capacity;
    if (want > capacity) {
      // Grown as resize would (twice the size, or what is wanted), but explicitly, so that the
      // new memory asks for huge pages before it is touched.
      for (std::vector<double>& col : out_.values) col.reserve(std::max(2 * room_, want));
      AdviseHugePagesForColumns(out_.values);
    }
    for (std::size_t c = 0; c < out_.values.size(); ++c) {
      out_.values[c].resize(want);
      dst_[c] = out_.values[c].data();
    }
    room_ = want;
  }

  void Value(int slot, int field, std::string_view text) {
    std::string_view s = text;
    while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
    while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
    if (s.empty() || s == "NA") {
      dst_[slot][rows_] = kMissing;
      return;
    }
    const char* first = s.data();
    if (*first == '+') ++first;
    double v = 0;
    const auto [ptr, ec] = std::from_chars(first, s.data() + s.size(), v);
    if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v)) {
      if (ec == std::errc::result_out_of_range) {
        Bad(slot, field, "expected a finite number, got \"" + Printable(s) + "\" (out of range)");
      }
      const bool non_finite = ec == std::errc() && ptr == s.data() + s.size();
      Bad(slot, field,
          non_finite ? "expected a finite number or an empty field for a missing value, got \"" +
                           Printable(s) + "\""
                     : "expected a number, got \"" + Printable(s) + "\"");
    }
    dst_[slot][rows_] = v;
  }

  [[noreturn]] void Bad(int slot, int field, const std::string& problem) {
    throw InputError(
        {.file = name_, .line = line_no_, .column = field + 1, .field = "column \"" + requested_[slot] + "\""},
        problem);
  }

  const std::string& name_;
  const std::vector<std::string>& requested_;
  const CsvReadOptions& options_;
  CsvColumns& out_;
  std::int64_t line_no_ = 0;
  std::size_t n_fields_ = 0;
  std::vector<int> slot_of_field_;  // field index -> requested column, or -1
  std::vector<double*> dst_;         // each requested column's data
  std::size_t rows_ = 0;             // rows stored
  std::size_t room_ = 0;             // rows the columns are sized for (>= rows_)
  bool skipped_ = true;
};

}  // namespace

std::int64_t CsvColumns::LineOfRow(std::size_t row) const {
  auto it = std::upper_bound(line_runs.begin(), line_runs.end(), row,
                             [](std::size_t r, const auto& run) { return r < run.first; });
  if (it == line_runs.begin()) return 0;
  --it;
  return it->second + static_cast<std::int64_t>(row - it->first);
}

CsvColumns ReadCsvColumns(const std::filesystem::path& path, const std::string& display_name,
                          const std::vector<std::string>& columns, const CsvReadOptions& options) {
  CsvColumns out;
  out.names = columns;
  out.field_index.assign(columns.size(), 0);
  out.values.resize(columns.size());

  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError({.file = display_name}, "expected a readable data file, found none");
  }
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) throw InputError({.file = display_name}, "expected a readable data file");
  out.bytes = std::filesystem::file_size(path, ec);

  Parser parser(display_name, columns, options, out);

  // No bigger than the file needs (plus the byte that shows the end): a small file's read
  // should not zero a whole chunk. A file that grows meanwhile doubles the buffer as a long line does.
  const std::uint64_t needed = ec ? options.chunk_bytes : out.bytes + 1;
  std::size_t size = std::max<std::size_t>(std::min<std::uint64_t>(options.chunk_bytes, needed), 4096);
  std::vector<char> buf(size);
  std::unique_ptr<BackgroundHash> hash;  // after buf: destroyed (and waited for) first
  if (options.hash) hash = std::make_unique<BackgroundHash>();
  std::size_t kept = 0;  // bytes of an unfinished line carried at the front of buf
  std::uint64_t consumed = 0;
  bool reserved = false;
  while (true) {
    if (kept == size) {
      if (size >= kMaxLineBytes) {
        throw InputError({.file = display_name, .line = parser.line_no() + 1},
                         "expected lines shorter than 16 MiB (is this a text file?)");
      }
      size *= 2;
      buf.resize(size);
    }
    const std::size_t got = std::fread(buf.data() + kept, 1, size - kept, file.get());
    if (got == 0 && std::ferror(file.get())) {
      throw InputError({.file = display_name}, "read error");
    }
    if (hash && got > 0) hash->Start(buf.data() + kept, got);
    const std::size_t avail = kept + got;
    const bool eof = got == 0;
    // Only whole lines are parsed; the unfinished last line waits for the next read.
    const void* last_nl = avail > 0 ? ::memrchr(buf.data(), '\n', avail) : nullptr;
    const std::size_t whole = last_nl ? static_cast<const char*>(last_nl) - buf.data() + 1 : 0;
    std::size_t start = 0;
    while (start < whole) {
      if (parser.has_header()) {
        start = static_cast<std::size_t>(parser.FastRows(buf.data() + start, buf.data() + whole) - buf.data());
        if (start == whole) break;
      }
      const void* nl = std::memchr(buf.data() + start, '\n', whole - start);
      const std::size_t end = static_cast<const char*>(nl) - buf.data();
      parser.Line(std::string_view(buf.data() + start, end - start));
      start = end + 1;
    }
    if (eof) {
      if (start < avail) parser.Line(std::string_view(buf.data() + start, avail - start));
      break;
    }
    consumed += start;
    // Size the columns once from the first chunk's bytes per row, so that a large file is
    // not copied by repeated vector growth (peak memory stays near the parsed doubles).
    if (!reserved && parser.rows() > 0 && consumed > 0 && out.bytes > consumed) {
      const double bytes_per_row = static_cast<double>(consumed) / static_cast<double>(parser.rows());
      const double estimate = 1.05 * static_cast<double>(out.bytes) / bytes_per_row + 16;
      parser.Reserve(static_cast<std::size_t>(std::min(estimate, static_cast<double>(kMaxReserveRows))));
      reserved = true;
    }
    kept = avail - start;
    if (hash) hash->Wait();  // the hash thread reads buf until then
    std::memmove(buf.data(), buf.data() + start, kept);
  }
  parser.Finish();
  if (hash) out.sha256 = hash->HexDigest();
  return out;
}

}  // namespace trackride
