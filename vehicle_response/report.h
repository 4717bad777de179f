// What `trackride respond`, `modes` and `vehicles` compute and print, as library calls, so that
// the commands stay thin and the end-to-end pipeline and the tests call the same functions.
#pragma once

#include <optional>
#include <string>

#include "core/artefact.h"
#include "vehicle_response/response.h"

namespace trackride::vehicle_response {

struct RespondOptions {
  double speed_mps = 0;
  BandOptions bands;
  FlangeSolveOptions flange;
  bool linear_only = false;  // ignore flange contact (tread stiffness only)
  void Validate() const;     // speed in kModelSpeed_mph (CheckModelSpeed), and the nested options
};

struct RespondResult {
  std::string vehicle;
  std::string input;  // InputSpectrum::Describe()
  BandRmsResult rms;
  bool flange_contact_solved = false;
  double flange_max_residual_m = 0;
  int flange_max_iterations = 0;
  int flange_nodes_in_contact = 0;
  int flange_nodes = 0;
  double min_rcond = 1;  // quality of the linear solves
};

// Band rms of every output at one speed (eq 2.62-2.63, 4.1), wheel-rail forces (eq 4.24-4.29),
// with the describing-function solve for a lateral model with flange contact (eq 5.24-5.27).
// Throws ValueError naming "input" if the spectrum's quantity is not the vehicle's input
// quantity (or, for flange contact, is not a power law with n > 1), "speed_mps" if the vehicle
// is unstable at the speed.
RespondResult Respond(const Vehicle& v, const LinearSystem& s, const InputSpectrum& input,
                      const RespondOptions& o);

Json ToJson(const RespondResult& r);
std::string FormatText(const RespondResult& r);  // a table: band rows, output columns

// Transfer functions from the track input at the leading wheel to every output over a grid
// (eq 2.38): displacement H and acceleration omega^2 H. A flange-contact model uses the solved
// describing function when `alignment` is given (eq 5.24-5.27), else the tread-only response.
struct TransferTable {
  std::string vehicle;
  double speed_mps = 0;
  std::vector<double> freq_hz;
  std::vector<std::string> names, units;  // units of H: "m/m" or "rad/m"
  Eigen::MatrixXcd h;                     // outputs x frequencies
  bool describing_function = false;
};
TransferTable Transfer(const LinearSystem& s, const FrequencyGridOptions& grid, double speed_mps,
                       const InputSpectrum* alignment, const FlangeSolveOptions& o = {});
Json ToJson(const TransferTable& t);
std::string FormatText(const TransferTable& t);

Json ToJson(const LinearSystem& s, const ModesResult& m,
            const std::optional<CriticalSpeedResult>& c);
std::string FormatText(const LinearSystem& s, const ModesResult& m,
                       const std::optional<CriticalSpeedResult>& c);

// One catalogue line / JSON object per vehicle.
Json VehicleSummaryJson(const Vehicle& v, const LinearSystem& s);

// docs/validation.md: the thesis's resonance tables beside the computed modes (catalogue
// vehicles' [[thesis_resonance]] entries), the k2 decision of the unit train (erratum 11),
// the two-axle closed form and the chapter 5 checks. Deterministic text.
std::string ValidationMarkdown();

}  // namespace trackride::vehicle_response
