#include "pipeline/model_store.h"

#include <algorithm>

#include "core/units.h"

namespace trackride::pipeline {

std::shared_ptr<const VehicleResponseModel> ModelStore::Get(const vehicle_response::VehicleSource& source,
                                                            const vehicle_response::BandOptions& bands) {
  const Key key{.sha256 = source.file.sha256, .path = source.file.path, .lo_hz = bands.lo_hz, .hi_hz = bands.hi_hz,
                .points_per_band = bands.points_per_band};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = models_.find(key);
    if (it != models_.end()) {
      it->second.last_use = ++uses_;
      return it->second.model;
    }
  }
  // Built outside the lock (modes and factorisations take milliseconds): two runs that build
  // the same model at once build the same one, and the first stored is kept.
  auto built = std::make_shared<const VehicleResponseModel>(
      vehicle_response::ParseVehicleToml(source.text, source.file.path), bands, MphToMps(2), memo_budget_bytes_);
  std::lock_guard<std::mutex> lock(mutex_);
  auto [it, inserted] = models_.emplace(key, Entry{std::move(built), 0});
  it->second.last_use = ++uses_;
  if (inserted && models_.size() > max_models_) {
    // A run that still holds the evicted model keeps it alive (shared_ptr) until it is done.
    const auto oldest = std::min_element(models_.begin(), models_.end(), [](const auto& a, const auto& b) {
      return a.second.last_use < b.second.last_use;
    });
    models_.erase(oldest);
  }
  return it->second.model;
}

std::size_t ModelStore::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return models_.size();
}

std::size_t ModelStore::memo_bytes() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::size_t n = 0;
  for (const auto& [key, e] : models_) n += e.model->memo_bytes();
  return n;
}

}  // namespace trackride::pipeline
