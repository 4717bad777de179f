#include "vehicle_response/catalogue.h"

#include "core/data_dir.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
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

Vehicle LoadVehicle(const std::string& s, const std::string& option) {
  std::error_code ec;
  if (fs::is_regular_file(s, ec)) return LoadVehicleFile(s, s);
  const auto names = CatalogueNames();
  if (std::find(names.begin(), names.end(), s) != names.end()) {
    // Messages and artefacts name the catalogue entry, never an absolute path.
    return LoadVehicleFile((fs::path(CatalogueDir()) / (s + ".toml")).string(),
                           "catalogue/" + s + ".toml");
  }
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw InputError(InputLocation{.field = option},
                   "\"" + s + "\" is neither a vehicle file nor a catalogue name" + DidYouMean(s, names) +
                       "; expected one of " + list);
}

VehicleSource ReadVehicleSource(const std::string& s, const std::string& option) {
  std::error_code ec;
  std::string path = s, display = s;
  if (!fs::is_regular_file(s, ec)) {
    const auto names = CatalogueNames();
    if (std::find(names.begin(), names.end(), s) == names.end()) {
      LoadVehicle(s, option);  // throws the error naming the catalogue
      throw std::logic_error("ReadVehicleSource: " + s + " neither a file nor a catalogue name");
    }
    path = (fs::path(CatalogueDir()) / (s + ".toml")).string();
    display = "catalogue/" + s + ".toml";
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    // As LoadVehicleFile says it.
    throw InputError(InputLocation{.file = display},
                     "cannot read the vehicle file (expected a TOML file or a catalogue name; see trackride vehicles)");
  }
  std::stringstream text;
  text << in.rdbuf();
  VehicleSource r{.file = {display, ""}, .text = text.str()};
  r.file.sha256 = Sha256Hex(r.text);
  return r;
}

InputFile VehicleInputFile(const std::string& s, const std::string& option) {
  std::error_code ec;
  if (fs::is_regular_file(s, ec)) return InputFile{s, Sha256File(s)};
  const auto names = CatalogueNames();
  if (std::find(names.begin(), names.end(), s) != names.end()) {
    return InputFile{"catalogue/" + s + ".toml", Sha256File(fs::path(CatalogueDir()) / (s + ".toml"))};
  }
  LoadVehicle(s, option);  // throws the error naming the catalogue
  throw std::logic_error("VehicleInputFile: " + s + " neither a file nor a catalogue name");
}

}  // namespace trackride::vehicle_response
