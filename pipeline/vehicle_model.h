// The vehicle models of vehicle_response, seen by the speeds stage through its ResponseModel
// interface (speeds/search.h). This layer composes the two stages; neither includes the other.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "speeds/search.h"
#include "vehicle_response/response.h"
#include "vehicle_response/vehicle.h"

namespace trackride::pipeline {

// A catalogue vehicle (or a user's vehicle file) evaluated over base-10 one-third-octave bands.
// The frequency response is factored once per frequency and reused at every speed (vertical
// models; ResponseCache), or once per speed for a model with creep; a model with flange
// contact is solved with its describing function at each speed and input (eq 5.24-5.27).
class VehicleResponseModel : public speeds::ResponseModel {
 public:
  VehicleResponseModel(vehicle_response::Vehicle v, const vehicle_response::BandOptions& bands);

  const std::string& vehicle() const override { return vehicle_.name; }
  Quantity input_quantity() const override { return quantity_; }
  const std::vector<std::string>& output_names() const override { return names_; }
  bool output_is_translation(std::size_t i) const override { return system_.outputs.at(i).unit == "m"; }
  const std::vector<speeds::BandInfo>& bands() const override { return bands_; }
  bool linear() const override { return system_.flanges.empty(); }
  std::vector<speeds::OutputRms> Evaluate(double speed_mps, const speeds::TrackInput& input) const override;

  const vehicle_response::Vehicle& vehicle_data() const { return vehicle_; }
  const vehicle_response::LinearSystem& system() const { return system_; }

 protected:
  // Band rms of every output from its transfer functions at the band grid's nodes.
  std::vector<speeds::OutputRms> Rms(double speed_mps, const vehicle_response::InputSpectrum& input,
                                     const Eigen::MatrixXcd& h) const;
  const vehicle_response::BandGrid& grid() const { return grid_; }

 private:
  Eigen::MatrixXcd Transfer(double speed_mps, const vehicle_response::InputSpectrum& input) const;

  vehicle_response::Vehicle vehicle_;
  vehicle_response::LinearSystem system_;
  Quantity quantity_ = Quantity::kVerticalProfile;
  vehicle_response::BandGrid grid_;
  std::vector<speeds::BandInfo> bands_;
  std::vector<std::string> names_;
  std::optional<vehicle_response::ResponseCache> cache_;  // speed-independent A(omega)
  // The last speed's transfer functions of a linear model (the search asks several inputs at
  // one speed).
  mutable std::mutex last_mutex_;
  mutable std::optional<std::pair<double, Eigen::MatrixXcd>> last_;
};

// The reference path for the benchmark and the tests: the same model, every transfer function
// built and solved afresh at every frequency and speed (vehicle_response::SolveDirect, eq 2.38),
// nothing reused. A model with flange contact is solved as VehicleResponseModel solves it.
class DirectResponseModel : public VehicleResponseModel {
 public:
  using VehicleResponseModel::VehicleResponseModel;
  std::vector<speeds::OutputRms> Evaluate(double speed_mps, const speeds::TrackInput& input) const override;
};

// The speeds stage's view of a roughness input as vehicle_response's spectrum.
vehicle_response::InputSpectrum ToInputSpectrum(const speeds::TrackInput& t);

}  // namespace trackride::pipeline
