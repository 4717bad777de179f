// Shared helpers of the vehicle_response tests.
#pragma once

#include <string>

#include "core/error.h"
#include "core/units.h"
#include "vehicle_response/vehicle.h"

namespace trackride::vehicle_response::testing {

// A single mass on a spring and damper to one input: the 1-DOF oscillator.
inline std::string OneDofToml(double m, double k, double c) {
  return "[vehicle]\nname = \"one_dof\"\nplane = \"vertical\"\n"
         "[[body]]\nname = \"mass\"\nmass_kg = " + std::to_string(m) + "\n"
         "[[input]]\nname = \"wheel\"\ndistance_m = 0\n"
         "[[element]]\nname = \"suspension\"\nfrom = \"mass\"\nto = \"wheel\"\nstiffness = " +
         std::to_string(k) + "\ndamping = " + std::to_string(c) + "\n"
         "[[output]]\nname = \"mass\"\nbody = \"mass\"\n";
}

// The one-line error a malformed vehicle file is rejected with (read and assembled), or
// "no error".
inline std::string ErrorOf(const std::string& toml) {
  try {
    Assemble(ParseVehicleToml(toml, "bad.toml"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace trackride::vehicle_response::testing
