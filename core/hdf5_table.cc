#include "core/hdf5_table.h"

#include <hdf5.h>

// trackride run reads and writes several surveys' files on threads at once.
#ifndef H5_HAVE_THREADSAFE
#error "trackride needs a thread-safe HDF5 library (Debian's libhdf5-dev is built thread-safe)"
#endif

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "core/artefact.h"
#include "core/error.h"

namespace trackride {

// An HDF5 identifier closed by its own function when it goes out of scope (outside the anonymous
// namespace: Hdf5TableWriter's handles hold them).
class Hdf5Id {
 public:
  Hdf5Id() = default;
  Hdf5Id(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Hdf5Id() { Reset(); }
  Hdf5Id(Hdf5Id&& o) noexcept : id_(o.id_), close_(o.close_) { o.id_ = H5I_INVALID_HID; }
  Hdf5Id& operator=(Hdf5Id&& o) noexcept {
    if (this != &o) {
      Reset();
      id_ = o.id_;
      close_ = o.close_;
      o.id_ = H5I_INVALID_HID;
    }
    return *this;
  }
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }
  // Closes now; false if HDF5 reports an error (a write that did not complete).
  bool Close() {
    const bool ok = id_ < 0 || close_(id_) >= 0;
    id_ = H5I_INVALID_HID;
    return ok;
  }

 private:
  void Reset() {
    if (id_ >= 0) close_(id_);
    id_ = H5I_INVALID_HID;
  }
  hid_t id_ = H5I_INVALID_HID;
  herr_t (*close_)(hid_t) = nullptr;
};

namespace {

// Called by every entry point before HDF5 is used. HDF5 prints its error stack to stderr unless
// told not to; the stack is per thread in a thread-safe build, so it is silenced for the thread
// it runs on. And the library is not shut down at exit: after a close that failed (a full disk)
// HDF5 1.10 keeps the file's id, though it has closed its descriptor, and closing it again or
// the library's shutdown crashes on it. The writer never touches that id again (Hdf5Id::Close
// forgets it), and every other file is closed here anyway.
void UseHdf5() {
  static const bool once = [] {
    H5dont_atexit();
    return true;
  }();
  (void)once;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

std::string TypeName(Hdf5Type t) {
  switch (t) {
    case Hdf5Type::kFloat64:
      return "64-bit little-endian floats";
    case Hdf5Type::kUint32:
      return "unsigned 32-bit little-endian integers";
    case Hdf5Type::kUint8:
      return "unsigned 8-bit integers";
  }
  return "numbers";
}

hid_t FileType(Hdf5Type t) {
  switch (t) {
    case Hdf5Type::kFloat64:
      return H5T_IEEE_F64LE;
    case Hdf5Type::kUint32:
      return H5T_STD_U32LE;
    case Hdf5Type::kUint8:
      return H5T_STD_U8LE;
  }
  return H5T_IEEE_F64LE;
}

// `error` is errno as the failed call left it: the system's reason, where it gave one.
InputError WriteError(const std::filesystem::path& path, const std::string& what, int error) {
  return InputError({.file = path.string(), .field = "--out"},
                    "could not write the HDF5 file completely (" + what + ")" +
                        (error != 0 ? std::string(": ") + std::strerror(error) : std::string()));
}

// A string attribute's text, or nullopt if it has none or it is not a fixed-length string.
std::optional<std::string> StringAttribute(hid_t object, const char* name) {
  if (H5Aexists(object, name) <= 0) return std::nullopt;
  const Hdf5Id a(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  if (!a.ok()) return std::nullopt;
  const Hdf5Id type(H5Aget_type(a.get()), H5Tclose);
  if (!type.ok() || H5Tget_class(type.get()) != H5T_STRING || H5Tis_variable_str(type.get()) != 0) {
    return std::nullopt;
  }
  const std::size_t size = H5Tget_size(type.get());
  const Hdf5Id space(H5Aget_space(a.get()), H5Sclose);
  if (size == 0 || size > 4096 || !space.ok() || H5Sget_simple_extent_npoints(space.get()) != 1)
    return std::nullopt;
  std::string text(size, '\0');
  if (H5Aread(a.get(), type.get(), text.data()) < 0) return std::nullopt;
  text.resize(text.find('\0') == std::string::npos ? size : text.find('\0'));
  return text;
}

// File access without HDF5's own file lock: the output folder has its lock (core/output_folder.h),
// a reader only reads, and a lock would fail on file systems without flock (some network shares).
Hdf5Id UnlockedAccess() {
  Hdf5Id fapl(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
  if (fapl.ok() && H5Pset_file_locking(fapl.get(), false, true) < 0) return {};
  return fapl;
}

// Rows [first, first + count) of the one-dimensional dataset `d`: its selected file space, and
// the memory space of `count` values.
struct RowSelection {
  Hdf5Id file, memory;
  bool ok() const { return file.ok() && memory.ok(); }
};
RowSelection SelectRows(hid_t d, std::uint64_t first, std::uint64_t count) {
  RowSelection r{Hdf5Id(H5Dget_space(d), H5Sclose), {}};
  const hsize_t start[1] = {first};
  const hsize_t n[1] = {count};
  r.memory = Hdf5Id(H5Screate_simple(1, n, nullptr), H5Sclose);
  if (r.file.ok() &&
      H5Sselect_hyperslab(r.file.get(), H5S_SELECT_SET, start, nullptr, n, nullptr) < 0)
    r.file = {};
  return r;
}

}  // namespace

struct Hdf5TableWriter::Handles {
  Hdf5Id file;
  std::vector<Hdf5Id> datasets;
};

Hdf5TableWriter::Hdf5TableWriter(std::filesystem::path path, std::uint64_t rows)
    : path_(std::move(path)), rows_(rows), h_(std::make_unique<Handles>()) {
  UseHdf5();
  errno = 0;
  // No creation or modification times in the object headers: the bytes depend on the values only.
  const Hdf5Id fcpl(H5Pcreate(H5P_FILE_CREATE), H5Pclose);
  if (!fcpl.ok() || H5Pset_obj_track_times(fcpl.get(), false) < 0)
    throw WriteError(path_, "file properties", errno);
  const Hdf5Id fapl = UnlockedAccess();
  if (!fapl.ok()) throw WriteError(path_, "file access properties", errno);
  h_->file = Hdf5Id(H5Fcreate(path_.c_str(), H5F_ACC_TRUNC, fcpl.get(), fapl.get()), H5Fclose);
  if (!h_->file.ok()) {
    throw InputError({.file = path_.string(), .field = "--out"},
                     "expected a writable output folder (cannot create the HDF5 file)");
  }
}

Hdf5TableWriter::~Hdf5TableWriter() {
  if (h_ == nullptr) return;
  h_.reset();  // not finished: an error on the way, so no part of it stays
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}

std::size_t Hdf5TableWriter::AddColumn(const std::string& name, const std::string& unit,
                                       Hdf5Type type) {
  if (h_ == nullptr) throw std::logic_error("Hdf5TableWriter::AddColumn: after Finish");
  UseHdf5();
  errno = 0;
  const hsize_t dims[1] = {rows_};
  const Hdf5Id space(H5Screate_simple(1, dims, nullptr), H5Sclose);
  const Hdf5Id dcpl(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (!space.ok() || !dcpl.ok() || H5Pset_obj_track_times(dcpl.get(), false) < 0) {
    throw WriteError(path_, "dataset " + name, errno);
  }
  Hdf5Id d(H5Dcreate2(h_->file.get(), name.c_str(), FileType(type), space.get(), H5P_DEFAULT,
                      dcpl.get(), H5P_DEFAULT),
           H5Dclose);
  if (!d.ok()) throw WriteError(path_, "dataset " + name, errno);
  const Hdf5Id text(H5Tcopy(H5T_C_S1), H5Tclose);
  const Hdf5Id scalar(H5Screate(H5S_SCALAR), H5Sclose);
  // A C string with its terminating NUL, as HDF5's own tools expect of a null-terminated string.
  if (!text.ok() || !scalar.ok() || H5Tset_size(text.get(), unit.size() + 1) < 0) {
    throw WriteError(path_, "unit of " + name, errno);
  }
  const Hdf5Id a(H5Acreate2(d.get(), "unit", text.get(), scalar.get(), H5P_DEFAULT, H5P_DEFAULT),
                 H5Aclose);
  if (!a.ok() || H5Awrite(a.get(), text.get(), unit.c_str()) < 0)
    throw WriteError(path_, "unit of " + name, errno);
  h_->datasets.push_back(std::move(d));
  types_.push_back(type);
  names_.push_back(name);
  return h_->datasets.size() - 1;
}

void Hdf5TableWriter::Write(std::size_t column, std::uint64_t first,
                            std::span<const double> values) {
  if (h_ == nullptr || column >= h_->datasets.size() || first > rows_ ||
      values.size() > rows_ - first) {
    throw std::logic_error("Hdf5TableWriter::Write: no such column or rows");
  }
  if (values.empty()) return;
  if (types_[column] != Hdf5Type::kFloat64) {
    const double max = types_[column] == Hdf5Type::kUint8 ? 255.0 : 4294967295.0;
    for (double v : values) {
      if (!(v >= 0 && v <= max && v == std::floor(v))) {
        throw std::logic_error("Hdf5TableWriter::Write: dataset " + names_[column] +
                               " takes whole numbers in range, got " + FormatDouble(v));
      }
    }
  }
  UseHdf5();
  errno = 0;
  const hid_t d = h_->datasets[column].get();
  const RowSelection rows = SelectRows(d, first, values.size());
  if (!rows.ok() || H5Dwrite(d, H5T_NATIVE_DOUBLE, rows.memory.get(), rows.file.get(), H5P_DEFAULT,
                             values.data()) < 0) {
    throw WriteError(path_, "values of dataset " + names_[column], errno);
  }
}

std::string Hdf5TableWriter::Finish() {
  if (h_ == nullptr) throw std::logic_error("Hdf5TableWriter::Finish: called twice");
  UseHdf5();
  int error = 0;  // the first failure's reason
  bool ok = true;
  for (Hdf5Id& d : h_->datasets) {
    errno = 0;
    if (!d.Close() && ok) {
      ok = false;
      error = errno;
    }
  }
  errno = 0;
  if (!h_->file.Close() && ok) {
    ok = false;
    error = errno;
  }
  if (!ok) throw WriteError(path_, "closing it", error);  // the destructor removes it
  h_.reset();
  WriteDelayForTests();
  return Sha256File(path_);
}

struct Hdf5TableReader::Handles {
  Hdf5Id file;
  std::vector<Hdf5Id> datasets;
};

Hdf5TableReader::Hdf5TableReader(const std::filesystem::path& path, std::string display,
                                 const std::string& expected_sha256, const std::string& json_file,
                                 const std::string& hash_field)
    : display_(std::move(display)), json_file_(json_file), h_(std::make_unique<Handles>()) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError({.file = display_},
                     "expected a readable HDF5 file (named in " + json_file + ")");
  }
  file_bytes_ = std::filesystem::file_size(path, ec);
  if (ec)
    throw InputError({.file = display_},
                     "expected a readable HDF5 file (named in " + json_file + ")");
  if (Sha256File(path) != expected_sha256) {
    throw ForeignFileError({.file = json_file, .field = hash_field},
                           "expected the SHA-256 of the HDF5 file written with this file; " +
                               path.filename().string() +
                               " is another (from another write, or changed since)");
  }
  UseHdf5();
  const Hdf5Id fapl = UnlockedAccess();
  h_->file = Hdf5Id(fapl.ok() ? H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl.get()) : H5I_INVALID_HID,
                    H5Fclose);
  if (!h_->file.ok()) throw InputError({.file = display_}, "expected an HDF5 file");
}

Hdf5TableReader::~Hdf5TableReader() = default;

std::size_t Hdf5TableReader::Column(const std::string& name, const std::string& unit,
                                    std::uint64_t rows, Hdf5Type type) {
  UseHdf5();
  const InputLocation where{.file = display_, .field = name};
  const hid_t file = h_->file.get();
  H5L_info_t link;
  if (H5Lexists(file, name.c_str(), H5P_DEFAULT) <= 0)
    throw InputError(where, "expected a dataset " + name);
  if (H5Lget_info(file, name.c_str(), &link, H5P_DEFAULT) < 0 || link.type != H5L_TYPE_HARD) {
    throw InputError(where, "expected a dataset in this file, not a link");
  }
  Hdf5Id d(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!d.ok()) throw InputError(where, "expected a dataset");
  const Hdf5Id space(H5Dget_space(d.get()), H5Sclose);
  const Hdf5Id file_type(H5Dget_type(d.get()), H5Tclose);
  hsize_t dims[1] = {0};
  if (!space.ok() || !file_type.ok() || H5Sget_simple_extent_ndims(space.get()) != 1 ||
      H5Sget_simple_extent_dims(space.get(), dims, nullptr) != 1) {
    throw InputError(where, "expected a one-dimensional dataset");
  }
  if (dims[0] != rows) {
    throw InputError(where, "expected " + std::to_string(rows) + " values as " + json_file_ +
                                " lists, found " + std::to_string(dims[0]));
  }
  if (H5Tequal(file_type.get(), FileType(type)) <= 0)
    throw InputError(where, "expected " + TypeName(type));
  // Only the layout trackride writes: the values in this file's own bytes, the ones that were
  // hashed. Never a layout that reads other files (external storage, a virtual dataset) or whose
  // stated length needs no bytes behind it (chunks, filters): the length sizes memory.
  const Hdf5Id dcpl(H5Dget_create_plist(d.get()), H5Pclose);
  if (!dcpl.ok() || H5Pget_layout(dcpl.get()) != H5D_CONTIGUOUS ||
      H5Pget_external_count(dcpl.get()) != 0 || H5Pget_nfilters(dcpl.get()) != 0) {
    throw InputError(
        where,
        "expected a contiguous dataset without filters or external storage, as trackride "
        "writes");
  }
  const std::uint64_t bytes =
      rows * H5Tget_size(file_type.get());  // rows <= 2^53, at most 8 bytes each
  const haddr_t offset = H5Dget_offset(d.get());
  if (rows > 0 && (H5Dget_storage_size(d.get()) != bytes || offset == HADDR_UNDEF ||
                   offset > file_bytes_ || bytes > file_bytes_ - offset)) {
    throw InputError(where, "expected its " + std::to_string(rows) + " values stored in the file");
  }
  const std::optional<std::string> found = StringAttribute(d.get(), "unit");
  if (found != unit) {
    throw InputError(
        where,
        "expected the unit \"" + unit + "\" as " + json_file_ + " lists, found " +
            (found ? "\"" + *found + "\"" : std::string("none (or not a fixed-length string)")));
  }
  h_->datasets.push_back(std::move(d));
  names_.push_back(name);
  rows_.push_back(rows);
  return h_->datasets.size() - 1;
}

void Hdf5TableReader::Read(std::size_t column, std::uint64_t first, std::span<double> out) {
  if (column >= h_->datasets.size() || first > rows_[column] ||
      out.size() > rows_[column] - first) {
    throw std::logic_error("Hdf5TableReader::Read: no such column or rows");
  }
  if (out.empty()) return;
  UseHdf5();
  const hid_t d = h_->datasets[column].get();
  const RowSelection rows = SelectRows(d, first, out.size());
  if (!rows.ok() || H5Dread(d, H5T_NATIVE_DOUBLE, rows.memory.get(), rows.file.get(), H5P_DEFAULT,
                            out.data()) < 0) {
    throw InputError({.file = display_, .field = names_[column]}, "expected readable values");
  }
}

std::vector<std::vector<double>> ReadHdf5Columns(
    const std::filesystem::path& path, const std::string& display,
    const std::string& expected_sha256, const std::string& json_file, const std::string& hash_field,
    const std::vector<std::string>& names, const std::vector<std::string>& units,
    const std::vector<Hdf5Type>& types, std::uint64_t rows) {
  if (names.size() != units.size() || names.size() != types.size()) {
    throw std::logic_error("ReadHdf5Columns: a unit and a type per column");
  }
  Hdf5TableReader reader(path, display, expected_sha256, json_file, hash_field);
  std::vector<std::vector<double>> out(names.size());
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::size_t column = reader.Column(names[c], units[c], rows, types[c]);
    out[c].resize(rows);
    reader.Read(column, 0, out[c]);
    // As in a CSV, where "inf" is not a number: a value is finite or missing (NaN).
    for (std::size_t r = 0; r < out[c].size(); ++r) {
      if (std::isinf(out[c][r])) {
        throw InputError(
            {.file = display, .field = names[c] + "[" + std::to_string(r) + "]"},
            "expected a finite number or NaN (a missing value), got " + FormatDouble(out[c][r]));
      }
    }
  }
  return out;
}

}  // namespace trackride
