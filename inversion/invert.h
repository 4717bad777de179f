// Instrument inversion (eq 3.7): the track's own spectrum S_track = S_measured / |H|^2, only
// where the instrument sees the track. The library behind `trackride invert`.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/artefact.h"
#include "core/channel.h"
#include "core/hdf5_table.h"
#include "core/spectrum.h"
#include "core/spectrum_columns.h"
#include "inversion/response.h"

namespace trackride::inversion {

// The masking rule (docs/spectral.md). A bin is masked, never divided, when
//   (a) it was masked in the measured spectrum (e.g. bin 0), or
//   (b) a zero of H lies within guard_bins bins of it (the bin containing the zero, i.e. the
//       nearest bin, and guard_bins either side: the window's main lobe mixes neighbours), or
//   (c) |H| / nominal gain < water_level at the bin centre (a relative floor on |H|; where
//       the instrument barely sees the track, measurement noise would be amplified by
//       1/|H|^2 > 1/water_level^2), or > 1 / water_level (only the axle accelerometer's
//       vehicle correction exceeds its nominal gain: near the axle resonance the estimate is
//       dominated by the model and by leakage of the resonant peak), or
//   (d) where a chart's resampling gain G is divided out with |H|^2: (|H| / nominal)^2 G <
//       water_level^2, so that the water level bounds what the two together amplify.
struct InversionOptions {
  double water_level = 0.1;       // relative floor on |H|, [0, 1)
  std::size_t guard_bins = 1;     // <= 50
  std::optional<AxleModel> axle_correction;  // eq 3.21-3.23 for the axle accelerometer; off by default
  bool compensate_resampling = true;  // divide out a chart's resampling gain where ingest allows it
  // The per-row data file each artefact is written with: HDF5 (binary) or CSV (docs/formats.md).
  DataFormat data_format = DataFormat::kHdf5;
  void Validate() const;  // throws ValueError("water_level" / "guard_bins" / the axle model's)
  Json ToJson() const;
};

struct InversionResult {
  Spectrum track;                    // domain "track", value_unit "m", cycles/m; NaN density
                                     // and limits at masked bins; dof and mask as measured + rule
  std::vector<double> measured;      // the measured density on the Omega axis [value_unit^2/(cycles/m)]
  std::vector<double> response_sq;   // |H(Omega_k)|^2 [response unit]
  std::vector<double> resampling_gain;  // a chart's resampling power gain at Omega_k, divided
                                        // out with |H|^2 (empty unless compensated)
  std::vector<std::uint8_t> reason;  // MaskReason bits per bin (core/spectrum_columns.h; 0: used)
  std::vector<double> zeros_cpm;     // zeros of H within the band
  std::size_t bins_used = 0;
  std::size_t bins_masked = 0;
  double dof_surviving = 0;          // sum of nu over the unmasked bins
  Json report;                       // rule, response, counts, conventions for the artefact
};

// Inverts a measured spectrum (domain "measured") through the instrument's response. A
// spectrum in Hz is first put on the Omega axis with the speed: Omega = f / V,
// S(Omega) = V S(f) (eq 3.37), which needs speed_mps > 0 (InputError "channel.speed_mps").
// Throws InputError (field "spectrum.domain") for a spectrum that is already "track".
// `resampling` (a chart's, from ingest): where it says compensate, each bin is divided by its
// power gain too, S_track = S_measured / (|H|^2 G) (docs/spectral.md, "Chart resampling").
InversionResult Invert(const Spectrum& measured, const Response& response, const InversionOptions& options,
                       std::optional<double> speed_mps = std::nullopt,
                       const std::optional<ResamplingResponse>& resampling = std::nullopt);

}  // namespace trackride::inversion
