// The vehicle catalogue shipped with trackride (vehicle_response/catalogue/*.toml) and the
// lookup that lets a user's own TOML file stand wherever a catalogue name does.
#pragma once

#include <string>
#include <vector>

#include "core/artefact.h"
#include "vehicle_response/vehicle.h"

namespace trackride::vehicle_response {

// Folder of the catalogue: the data's vehicles/ (core/data_dir.h).
std::string CatalogueDir();
// Names of the catalogue's vehicles (file stems), sorted.
std::vector<std::string> CatalogueNames();
// A path to an existing file is read as a vehicle file; otherwise `name_or_path` must be a
// catalogue name. Throws InputError (field `option`) listing the catalogue otherwise.
Vehicle LoadVehicle(const std::string& name_or_path, const std::string& option = "VEHICLE");
// Whether LoadVehicle would read the catalogue (true) or a user's file (false).
bool IsCatalogueName(const std::string& name_or_path);
// The provenance entry of the vehicle file LoadVehicle(name_or_path) reads: its path as given
// (a catalogue entry as "catalogue/NAME.toml", never an absolute path) and the SHA-256 of its
// bytes. Throws InputError as LoadVehicle does.
InputFile VehicleInputFile(const std::string& name_or_path, const std::string& option = "VEHICLE");

// The bytes LoadVehicle(name_or_path) reads, read once, with their provenance entry
// (VehicleInputFile): ParseVehicleToml(text, file.path) is LoadVehicle's vehicle, and a model
// built from it is the model of exactly the bytes the entry's hash names, whatever happens to
// the file afterwards. Throws InputError as LoadVehicle does.
struct VehicleSource {
  InputFile file;  // file.path is also the name messages give the file
  std::string text;
};
VehicleSource ReadVehicleSource(const std::string& name_or_path, const std::string& option = "VEHICLE");

}  // namespace trackride::vehicle_response
