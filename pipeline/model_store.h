// The vehicle models of a process, each built once per vehicle file content and band options
// and shared, with its memos (vehicle_model.h), by every survey run that asks for it:
// `trackride run` gives one store to all its runs; a single command's stage makes its own.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "pipeline/vehicle_model.h"
#include "vehicle_response/catalogue.h"
#include "vehicle_response/response.h"

namespace trackride::pipeline {

class ModelStore {
 public:
  // At most max_models models are held (the least recently asked for goes first). Each holds
  // its factorisations (a few MB: a single run with no memos peaks at 22 MB) and memos of at most
  // memo_budget_bytes. Measured over 40 synthetic survey runs (bench/nightly, --jobs 1), the 8
  // models of the manriding classes held 95 MB of memos and the process peaked at 125 MB (26 MB
  // without the store). The gondola car's grid speeds alone need 23 MB: at 24 MiB for all memos,
  // 16 MiB cost 15 % more CPU (108 MB peak), 8 MiB 30 % (84 MB). The default, 32 MiB, gives the
  // matrices those 24 MiB and the band rms per shape the other 8 (vehicle_model.h): 0.82 of the
  // CPU of 24 MiB shared, at the same peak.
  explicit ModelStore(std::size_t max_models = 16,
                      std::size_t memo_budget_bytes = VehicleResponseModel::kDefaultMemoBudgetBytes)
      : max_models_(max_models), memo_budget_bytes_(memo_budget_bytes) {}

  // The model of the vehicle file `source` (vehicle_response::ReadVehicleSource) over `bands`:
  // built from its bytes on first use, the same object for the same bytes, name and bands after.
  // Throws as ParseVehicleToml and the model's constructor do; a model that cannot be built is
  // not kept.
  std::shared_ptr<const VehicleResponseModel> Get(const vehicle_response::VehicleSource& source,
                                                  const vehicle_response::BandOptions& bands);

  std::size_t size() const;
  std::size_t memo_bytes() const;  // over the models held

 private:
  // Everything a model's construction reads: the file's bytes (by hash), the name messages give
  // the file, and the band options (the slowest speed of its grid is the model's default).
  struct Key {
    std::string sha256, path;
    double lo_hz = 0, hi_hz = 0;
    int points_per_band = 0;
    auto operator<=>(const Key&) const = default;
  };
  struct Entry {
    std::shared_ptr<const VehicleResponseModel> model;
    std::uint64_t last_use = 0;
  };
  std::size_t max_models_;
  std::size_t memo_budget_bytes_;
  mutable std::mutex mutex_;
  std::map<Key, Entry> models_;
  std::uint64_t uses_ = 0;
};

}  // namespace trackride::pipeline
