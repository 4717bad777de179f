#include "vehicle_response/catalogue.h"

#include "core/data_dir.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "core/error.h"
#include "core/toml_reader.h"

namespace trackride::vehicle_response {

namespace fs = std::filesystem;

std::string CatalogueDir() { return DataPath(DataKind::kVehicles).string(); }

std::vector<std::string> CatalogueNames() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(CatalogueDir(), ec)) {
    if (e.path().extension() == ".toml") names.push_back(e.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

bool IsCatalogueName(const std::string& s) {
  std::error_code ec;
  if (fs::is_regular_file(s, ec)) return false;
  const auto names = CatalogueNames();
  return std::find(names.begin(), names.end(), s) != names.end();
}

namespace {

// Where a vehicle named on the command line or in a class file is read from: the file itself, or
// the catalogue's entry, which messages and artefacts name "catalogue/NAME.toml", never by an
// absolute path. Throws InputError naming `option` for a name that is neither.
struct VehiclePath {
  std::string path, display;
};
VehiclePath Resolve(const std::string& s, const std::string& option) {
  std::error_code ec;
  if (fs::is_regular_file(s, ec)) return {s, s};
  const auto names = CatalogueNames();
  if (std::find(names.begin(), names.end(), s) != names.end()) {
    return {(fs::path(CatalogueDir()) / (s + ".toml")).string(), "catalogue/" + s + ".toml"};
  }
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw InputError(InputLocation{.field = option},
                   "\"" + s + "\" is neither a vehicle file nor a catalogue name" + DidYouMean(s, names) +
                       "; expected one of " + list);
}

}  // namespace

Vehicle LoadVehicle(const std::string& s, const std::string& option) {
  const VehiclePath p = Resolve(s, option);
  return LoadVehicleFile(p.path, p.display);
}

VehicleSource ReadVehicleSource(const std::string& s, const std::string& option) {
  const VehiclePath p = Resolve(s, option);
  VehicleSource r{.file = {p.display, ""}, .text = ReadVehicleFileText(p.path, p.display)};
  r.file.sha256 = Sha256Hex(r.text);
  return r;
}

InputFile VehicleInputFile(const std::string& s, const std::string& option) {
  const VehiclePath p = Resolve(s, option);
  return InputFile{p.display, Sha256File(p.path)};
}

}  // namespace trackride::vehicle_response
