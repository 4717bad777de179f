// The per-row data of an artefact as an HDF5 file: one 1-D dataset per column, each with a
// "unit" attribute, no other objects (layout: docs/formats.md). h5py, MATLAB, R and HDF5's own
// tools read it. Written without object times, so the same values give the same bytes.
//
// A reader first checks the file's SHA-256 against the one its JSON states: that catches a file
// changed since, or one of another write. It is an integrity check, not a signature (whoever can
// change the file can change the JSON too), so the reader also takes only the plain layout
// trackride writes, whose values lie in the file's own bytes: never a link, external storage, a
// virtual dataset, chunks or filters. HDF5's parser itself is not hardened against hostile files.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "core/enum_names.h"

namespace trackride {

// Where an artefact's per-row data is: a binary HDF5 file (the default) or a CSV file, the same
// columns either way.
enum class DataFormat { kHdf5, kCsv };
// Also the artefact JSON's member that names the data file.
inline constexpr auto kDataFormatNames =
    MakeEnumNames<DataFormat>({{DataFormat::kHdf5, "hdf5"}, {DataFormat::kCsv, "csv"}});
inline std::string_view DataFormatName(DataFormat f) { return kDataFormatNames.Name(f); }

// The storage type of a dataset; values are handed over as doubles either way.
enum class Hdf5Type { kFloat64, kUint32, kUint8 };

// Writes an HDF5 table of `rows` rows into a staging folder:
//   Hdf5TableWriter w(dir / "x.h5", rows);
//   const std::size_t v = w.AddColumn("value", "m");
//   w.Write(v, 0, values);
//   const std::string sha256 = w.Finish();
// Throws InputError (field "--out") if the file cannot be written; a file not finished is
// removed.
class Hdf5TableWriter {
 public:
  Hdf5TableWriter(std::filesystem::path path, std::uint64_t rows);
  ~Hdf5TableWriter();
  Hdf5TableWriter(const Hdf5TableWriter&) = delete;
  Hdf5TableWriter& operator=(const Hdf5TableWriter&) = delete;

  // Adds the dataset `name` with the attribute unit = `unit`; returns its index for Write.
  std::size_t AddColumn(const std::string& name, const std::string& unit,
                        Hdf5Type type = Hdf5Type::kFloat64);
  // Writes `values` into column `column` from row `first`. A NaN is stored as NaN (a missing
  // value); an integer column takes exact non-negative integers only (std::logic_error).
  void Write(std::size_t column, std::uint64_t first, std::span<const double> values);
  // Closes the file and returns the SHA-256 (hex) of its bytes.
  std::string Finish();

 private:
  struct Handles;
  std::filesystem::path path_;
  std::uint64_t rows_;
  std::unique_ptr<Handles> h_;
  std::vector<Hdf5Type> types_;
  std::vector<std::string> names_;
};

// Reads an HDF5 table a column and a block of rows at a time, for a record too large to hold
// twice (a reader checks its rows as they come):
//   Hdf5TableReader r(path, display, sha256, json_file, "hdf5_sha256");  // the hash, first
//   const std::size_t v = r.Column("value", "m", rows);                  // shape, type, unit
//   r.Read(v, first, block);
// Errors as ReadHdf5Columns's.
class Hdf5TableReader {
 public:
  Hdf5TableReader(const std::filesystem::path& path, std::string display,
                  const std::string& expected_sha256, const std::string& json_file,
                  const std::string& hash_field);
  ~Hdf5TableReader();
  Hdf5TableReader(const Hdf5TableReader&) = delete;
  Hdf5TableReader& operator=(const Hdf5TableReader&) = delete;

  // Checks the dataset `name`: one-dimensional, `rows` values of `type`, contiguous in this file
  // (no link, filter, chunks or external storage), the attribute unit = `unit`; returns its
  // index for Read.
  std::size_t Column(const std::string& name, const std::string& unit, std::uint64_t rows,
                     Hdf5Type type = Hdf5Type::kFloat64);
  // Reads rows [first, first + out.size()) of column `column` into `out`, as doubles.
  void Read(std::size_t column, std::uint64_t first, std::span<double> out);

 private:
  struct Handles;
  std::string display_, json_file_;
  std::uint64_t file_bytes_ = 0;
  std::unique_ptr<Handles> h_;
  std::vector<std::string> names_;
  std::vector<std::uint64_t> rows_;
};

// Reads the columns `names` (whose "unit" attributes must be `units` and types `types`, one
// each) of the HDF5 table `path`, each a 1-D dataset of `rows` values, as doubles; a value is
// finite or NaN (missing), as in a CSV. First checks the file's SHA-256 against
// `expected_sha256`, the hash the JSON `json_file` states (field `hash_field`): ForeignFileError
// if it differs, before HDF5 opens it. `display` is how messages name the file. Throws
// InputError naming the file and the dataset otherwise.
std::vector<std::vector<double>> ReadHdf5Columns(
    const std::filesystem::path& path, const std::string& display,
    const std::string& expected_sha256, const std::string& json_file, const std::string& hash_field,
    const std::vector<std::string>& names, const std::vector<std::string>& units,
    const std::vector<Hdf5Type>& types, std::uint64_t rows);

}  // namespace trackride
