#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <random>

#include "core/artefact.h"
#include "core/csv.h"
#include "core/error.h"

namespace trackride {
namespace {

namespace fs = std::filesystem;

fs::path WriteTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / ("trackride_csv_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// Runs the reader and returns the InputError's message, or "" if it did not throw.
std::string ErrorOf(const std::string& text, std::vector<std::string> cols = {"x", "y"},
                    std::size_t chunk = 1 << 20) {
  const fs::path p = WriteTemp("err.csv", text);
  try {
    CsvReadOptions o;
    o.chunk_bytes = chunk;
    ReadCsvColumns(p, "f.csv", cols, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CsvReader, AcceptsBomCrlfCommentsAndPicksColumnsByName) {
  const fs::path p = WriteTemp("ok.csv",
                               "\xEF\xBB\xBF# exported by a digitiser\r\n"
                               "note, y ,x\r\n"
                               "a,1.5,0\r\n"
                               "\r\n"
                               "# a comment between rows\r\n"
                               "b, -2e-3 ,+0.25\r\n"
                               "c,,0.5\r\n"
                               "d,NA,0.75");  // no newline at the end
  const CsvColumns c = ReadCsvColumns(p, "ok.csv", {"x", "y"});
  ASSERT_EQ(c.rows(), 4u);
  EXPECT_EQ(c.values[0], (std::vector<double>{0, 0.25, 0.5, 0.75}));
  EXPECT_EQ(c.values[1][0], 1.5);
  EXPECT_EQ(c.values[1][1], -2e-3);
  EXPECT_TRUE(IsMissing(c.values[1][2]));
  EXPECT_TRUE(IsMissing(c.values[1][3]));
  EXPECT_EQ(c.field_index, (std::vector<int>{3, 2}));
  EXPECT_EQ(c.header_line, 2);
  EXPECT_EQ(c.LineOfRow(0), 3);
  EXPECT_EQ(c.LineOfRow(1), 6);  // after a blank line and a comment
  EXPECT_EQ(c.LineOfRow(3), 8);
  EXPECT_EQ(c.sha256.size(), 64u);
}

TEST(CsvReader, GivesTheSameAnswerWhateverTheChunkSize) {
  std::string text = "x,y\n";
  for (int i = 0; i < 5000; ++i) text += std::to_string(i) + "," + std::to_string(i * 0.001) + "\n";
  const fs::path p = WriteTemp("chunks.csv", text);
  const CsvColumns big = ReadCsvColumns(p, "c", {"y"});
  for (std::size_t chunk : {4096u, 4097u, 10000u}) {
    CsvReadOptions o;
    o.chunk_bytes = chunk;
    const CsvColumns small = ReadCsvColumns(p, "c", {"y"}, o);
    EXPECT_EQ(small.values, big.values);
    EXPECT_EQ(small.sha256, big.sha256);
    EXPECT_EQ(small.LineOfRow(4999), 5001);
  }
}

TEST(CsvReader, NamesFileLineAndColumnOfEveryError) {
  EXPECT_EQ(ErrorOf(""), "f.csv: expected a CSV file with a header row, found an empty file");
  EXPECT_EQ(ErrorOf("# only a comment\n\n"),
            "f.csv: expected a header row naming the columns, found only comments and blank lines");
  EXPECT_EQ(ErrorOf("x,y\n"), "f.csv:1: expected at least one data row after the header");
  EXPECT_EQ(ErrorOf("x,z\n1,2\n"),
            "f.csv:1: column \"y\": expected this column in the header; the header has: x, z");
  EXPECT_EQ(ErrorOf("x,y,x\n1,2,3\n"), "f.csv:1: column \"x\": expected one column of this name, found 2");
  EXPECT_EQ(ErrorOf("x,y\n1,2\n3,4,5\n"), "f.csv:3: malformed row: expected 2 fields as in the header, found 3");
  EXPECT_EQ(ErrorOf("x,y\n1,2\n3\n"), "f.csv:3: malformed row: expected 2 fields as in the header, found 1");
  EXPECT_EQ(ErrorOf("x,y\n1,2\n3,4.4.4\n"), "f.csv:3:2: column \"y\": expected a number, got \"4.4.4\"");
  EXPECT_EQ(ErrorOf("x,y\n1,nan\n"),
            "f.csv:2:2: column \"y\": expected a finite number or an empty field for a missing value, got \"nan\"");
  EXPECT_EQ(ErrorOf("x,y\n-inf,1\n"),
            "f.csv:2:1: column \"x\": expected a finite number or an empty field for a missing value, got \"-inf\"");
  EXPECT_EQ(ErrorOf("x,y\n1e999,1\n"), "f.csv:2:1: column \"x\": expected a finite number, got \"1e999\" (out of range)");
}

TEST(CsvReader, RejectsAMissingFile) {
  try {
    ReadCsvColumns("/nonexistent/f.csv", "survey/f.csv", {"x"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "survey/f.csv: expected a readable data file, found none");
  }
}

TEST(CsvReader, RejectsBinaryGarbageWithoutHanging) {
  std::string junk = "x,y\n";
  for (int i = 0; i < 70000; ++i) junk += static_cast<char>((i * 131) % 256 == '\n' ? 'a' : (i * 131) % 256);
  EXPECT_NE(ErrorOf(junk, {"x", "y"}, 4096), "");
}

}  // namespace
}  // namespace trackride

namespace trackride {
namespace {

// The reader's fast path (Clinger) must give exactly std::from_chars's correctly rounded
// value for every number, inside the fast path or not.
TEST(CsvReader, ParsesEveryNumberExactlyAsFromChars) {
  std::mt19937_64 rng(2024);
  std::vector<std::string> texts;
  for (int i = 0; i < 20000; ++i) {
    std::string t = (rng() % 3 == 0) ? "-" : "";
    const int int_digits = static_cast<int>(rng() % 8);
    const int frac_digits = static_cast<int>(rng() % 21);  // up to 28 digits: both paths
    for (int d = 0; d < int_digits; ++d) t += static_cast<char>('0' + rng() % 10);
    if (frac_digits > 0 || int_digits == 0) {
      t += '.';
      for (int d = 0; d < std::max(frac_digits, 1); ++d) t += static_cast<char>('0' + rng() % 10);
    }
    if (rng() % 4 == 0) t += "e" + std::to_string(static_cast<int>(rng() % 60) - 30);
    texts.push_back(t);
  }
  texts.insert(texts.end(), {"9007199254740993", "0.1", "-0", "1e22", "1e23", "123456789012345678901",
                             "4.9406564584124654e-324", "1.7976931348623157e308", "0.000000000000000000001"});
  std::string csv = "x\n";
  for (const std::string& t : texts) csv += t + "\n";
  const fs::path p = WriteTemp("numbers.csv", csv);
  const CsvColumns c = ReadCsvColumns(p, "numbers.csv", {"x"});
  ASSERT_EQ(c.rows(), texts.size());
  for (std::size_t i = 0; i < texts.size(); ++i) {
    double expected = 0;
    std::from_chars(texts[i].data(), texts[i].data() + texts[i].size(), expected);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(c.values[0][i]), std::bit_cast<std::uint64_t>(expected)) << texts[i];
  }
}

}  // namespace
}  // namespace trackride

namespace trackride {
namespace {

// Many rows (past the columns' growth blocks), fast-path rows mixed with rows that take the
// general path, hashed on the reader's second thread: values, lines and hash must all be
// exact, whatever the chunk size.
TEST(CsvReader, MixedRowsAcrossGrowthBlocksAndChunksAreExact) {
  std::string csv = "# mixed\nt,a\n";
  std::vector<double> want_t, want_a;
  for (int i = 0; i < 150000; ++i) {
    if (i == 70000) csv += "# a comment in the middle\n";
    const std::string t = std::to_string(i) + "." + std::to_string(i % 1000);
    const std::string a = (i % 2 ? "-" : "") + std::to_string(i % 7) + "." + std::to_string(i % 99991);
    double tv = 0, av = 0;
    std::from_chars(t.data(), t.data() + t.size(), tv);
    std::from_chars(a.data(), a.data() + a.size(), av);
    if (i % 1000 == 7) {
      csv += t + ",NA\n";  // the general path
      av = kMissing;
    } else if (i % 1000 == 8) {
      csv += "  " + t + " ,\t" + a + "\r\n";  // blanks and CRLF on the fast path
    } else {
      csv += t + "," + a + "\n";
    }
    want_t.push_back(tv);
    want_a.push_back(av);
  }
  const fs::path p = WriteTemp("mixed.csv", csv);
  for (std::size_t chunk : {4096u, 65536u, 1u << 20}) {
    CsvReadOptions o;
    o.chunk_bytes = chunk;
    const CsvColumns c = ReadCsvColumns(p, "mixed.csv", {"a", "t"}, o);
    ASSERT_EQ(c.rows(), want_t.size());
    EXPECT_EQ(c.values[1], want_t);
    for (std::size_t i = 0; i < want_a.size(); ++i) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(c.values[0][i]), std::bit_cast<std::uint64_t>(want_a[i])) << i;
    }
    EXPECT_EQ(c.LineOfRow(69999), 70002);
    EXPECT_EQ(c.LineOfRow(70000), 70004);
    EXPECT_EQ(c.sha256, Sha256File(p));
  }
}

}  // namespace
}  // namespace trackride

namespace trackride {
namespace {

// Columns of more than 4 MiB ask for huge pages; when the first chunk's bytes per row
// underestimate the rows (long rows first, short rows after), the columns grow past the
// reserved capacity into new memory. Values, lines and hash must be exact either way.
TEST(CsvReader, LargeColumnsAreExactWithinAndPastTheReservedCapacity) {
  const std::string note(60, 'a');
  for (const bool long_head : {false, true}) {
    std::string csv = "n,x,note\n";
    std::vector<double> want;
    std::mt19937_64 rng(7);
    const int rows = 600000;
    for (int i = 0; i < rows; ++i) {
      char x[32];
      const int len =
          std::snprintf(x, sizeof x, "%d.%06d", static_cast<int>(rng() % 2000000) - 1000000,
                        static_cast<int>(rng() % 1000000));
      double v = 0;
      std::from_chars(x, x + len, v);
      want.push_back(v);
      csv += std::to_string(i);
      csv += ',';
      csv.append(x, static_cast<std::size_t>(len));
      csv += ',';
      if (long_head && i < 20000) csv += note;  // about 80 bytes a row, against 20 after
      csv += '\n';
      if (i == 400000) csv += "# a comment\n";
    }
    const fs::path p = WriteTemp("large.csv", csv);
    const CsvColumns c = ReadCsvColumns(p, "large.csv", {"x", "n"});
    ASSERT_EQ(c.rows(), want.size()) << long_head;
    for (std::size_t i = 0; i < want.size(); ++i) {
      ASSERT_EQ(std::bit_cast<std::uint64_t>(c.values[0][i]), std::bit_cast<std::uint64_t>(want[i]))
          << i;
      ASSERT_EQ(c.values[1][i], static_cast<double>(i)) << i;
    }
    EXPECT_EQ(c.LineOfRow(400000), 400002);
    EXPECT_EQ(c.LineOfRow(400001), 400004);
    EXPECT_EQ(c.LineOfRow(rows - 1), rows + 2);
    EXPECT_EQ(c.sha256, Sha256File(p));
    fs::remove(p);
  }
}

}  // namespace
}  // namespace trackride
