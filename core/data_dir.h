// Where trackride finds the data it ships with: the vehicle catalogue, the acceptability
// criteria, the vehicle classes and the reference spectra, in <prefix>/share/trackride/<kind>/.
#pragma once

#include <filesystem>
#include <string_view>

#include "core/enum_names.h"

namespace trackride {

enum class DataKind { kVehicles, kCriteria, kClasses, kReferences };
// Each kind's folder name.
inline constexpr auto kDataKindNames =
    MakeEnumNames<DataKind>({{DataKind::kVehicles, "vehicles"},
                             {DataKind::kCriteria, "criteria"},
                             {DataKind::kClasses, "classes"},
                             {DataKind::kReferences, "references"}});

// Overrides the search (the commands' --data-dir). An empty path clears the override.
void SetDataDir(const std::filesystem::path& dir);

// The folder of one kind of shipped data, the first that exists of:
//   <SetDataDir>/<kind>, $TRACKRIDE_DATA/<kind>, and <an ancestor of the running executable's
//   folder, up to three levels>/share/trackride/<kind>: <prefix>/bin/../share/trackride of an
//   installed tree (wherever it was moved), or the build tree's share/trackride (CMake links it
//   to the source tree's data). No path is compiled in.
// With an override or $TRACKRIDE_DATA set, only that folder is tried. Throws InputError
// (field "--data-dir") if no folder exists.
std::filesystem::path DataPath(DataKind kind);

}  // namespace trackride
