// The vehicle models of vehicle_response, seen by the speeds stage through its ResponseModel
// interface (speeds/search.h). This layer composes the two stages; neither includes the other.
#pragma once

#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/units.h"
#include "speeds/search.h"
#include "vehicle_response/response.h"
#include "vehicle_response/vehicle.h"

namespace trackride::pipeline {

// A catalogue vehicle (or a user's vehicle file) evaluated over base-10 one-third-octave bands.
// The band nodes resolve |H|^2 (vehicle_response::MakeResolvingBandGrid): the wheel delays'
// ripple at the slowest speed searched and every mode's peak.
//  - A model without creep: its modes and grid are fixed; A(omega) is factored once per node and
//    reused at every speed (vehicle_response::ResponseCache).
//  - A model with creep (L0 + L1 / V): its modes are found at each speed; where one grows (above
//    the critical speed, §5.4) Evaluate says so instead of giving a response; otherwise its grid
//    follows that speed's modes, factored once per speed and shared by every input.
//  - A model with flange contact is solved with its describing function at each speed and input
//    (eq 5.24-5.27), on the tread-only factors of that speed, found once for every input.
// Every speed's transfer functions (or flange factors), and a linear model's band rms per input
// shape at A = 1, are kept for every input, class and thread that evaluates the model, up to
// memo_budget_bytes.
class VehicleResponseModel : public speeds::ResponseModel {
 public:
  VehicleResponseModel(vehicle_response::Vehicle v, const vehicle_response::BandOptions& bands,
                       double min_speed_mps = MphToMps(2),
                       std::size_t memo_budget_bytes = kDefaultMemoBudgetBytes);

  const std::string& vehicle() const override { return vehicle_.name; }
  Quantity input_quantity() const override { return quantity_; }
  const std::vector<std::string>& output_names() const override { return names_; }
  bool output_is_translation(std::size_t i) const override { return system_.outputs.at(i).unit == "m"; }
  const std::vector<speeds::BandInfo>& bands() const override { return bands_; }
  bool linear() const override { return system_.flanges.empty(); }
  speeds::ModelResponse Evaluate(double speed_mps, const speeds::TrackInput& input) const override;

  const vehicle_response::Vehicle& vehicle_data() const { return vehicle_; }
  const vehicle_response::LinearSystem& system() const { return system_; }

 protected:
  // The band grid at a speed, and the growing mode's frequency where the model is unstable.
  struct SpeedGrid {
    vehicle_response::BandGrid grid;
    std::optional<double> unstable_hz;
    std::size_t bytes() const {  // heap held
      return grid.bands.size() * sizeof(vehicle_response::Band) + grid.intervals.size() * sizeof(int) +
             grid.first.size() * sizeof(std::size_t) + grid.freq_hz.size() * sizeof(double);
    }
  };
  std::shared_ptr<const SpeedGrid> GridAt(double speed_mps) const;
  // Band rms of every output from its transfer functions at `grid`'s nodes.
  speeds::ModelResponse Rms(double speed_mps, const vehicle_response::InputSpectrum& input,
                            const vehicle_response::BandGrid& grid, const Eigen::MatrixXcd& h) const;
  // The search's view of band rms, refused if any is not a finite number.
  speeds::ModelResponse Checked(double speed_mps, const vehicle_response::InputSpectrum& input,
                                const vehicle_response::BandRmsResult& r) const;
  // Throws InputError naming the output, the input and the speed if any band rms of `r` is not
  // a finite number.
  void RequireFinite(double speed_mps, const vehicle_response::InputSpectrum& input,
                     const speeds::ModelResponse& r) const;

 public:
  // Heap held by the memos below, and the most they may hold (beyond it a speed's values are
  // computed and not kept: the same bits either way). A quarter of the budget is the band rms
  // per shape's alone: a few kB a speed, which the refinement's speeds revisit from one survey
  // run to the next; the matrices (|H|^2, flange factors, grids) cannot crowd them out.
  std::size_t memo_bytes() const;
  // The matrices' three quarters hold the gondola car's |H|^2 at every grid speed (model_store.h).
  static constexpr std::size_t kDefaultMemoBudgetBytes = std::size_t{32} << 20;

 private:
  // Memos keyed by the exact speed (the search's speeds are exact grid values), shared by every
  // class and thread that evaluates the model and, through a ModelStore, by the survey runs of
  // a process. A speed's value is computed outside the lock by the first thread that asks; one
  // that asks meanwhile waits for it rather than computing it again (two classes of one model
  // scan the same speeds in step). Values are held by shared_ptr through a shared_future, so a
  // reader's value stays valid whatever the memo does after the lock is released.
  template <class T>
  struct MemoEntry {
    std::shared_future<std::shared_ptr<const T>> value;
    std::size_t bytes = 0;  // 0 while it is computed
  };
  template <class K, class T>
  using KeyedMemo = std::map<K, MemoEntry<T>>;
  template <class T>
  using SpeedMemo = KeyedMemo<double, T>;
  // The value of `memo` at `key`, compute() on the first ask. Kept while the budget allows; an
  // error is given to every thread that waited for it and not kept (the next ask computes again).
  struct Budget {
    std::size_t used = 0, limit = 0;
  };
  template <class K, class T, class Compute>
  std::shared_ptr<const T> Memo(KeyedMemo<K, T>& memo, Budget& budget, const K& key, const Compute& compute) const;
  // A linear model's band rms at one speed for an input of A = 1 and a given shape (quantity is
  // the model's): every A of that shape is this times sqrt(A) (eq 2.63 is linear in S_u = A x
  // shape), always scaled from A = 1, so a result never depends on which A was asked first.
  struct ShapeKey {
    double speed_mps = 0;
    RoughnessLaw law = RoughnessLaw::kPower;
    double n = 0;
    double break_cpm = 0;
    auto operator<=>(const ShapeKey&) const = default;
  };
  // |H|^2 of a linear model's outputs at a speed (n_out x nodes, vehicle_response::Norms): all
  // that band rms reads of H, in half its memory.
  std::shared_ptr<const Eigen::MatrixXd> TransferAt(double speed_mps, const vehicle_response::BandGrid& grid) const;
  // A flange model's tread-only factors at a speed (vehicle_response::FactorFlangeContact).
  std::shared_ptr<const vehicle_response::FlangeFactors> FlangeAt(double speed_mps,
                                                                  const vehicle_response::BandGrid& grid) const;

  vehicle_response::Vehicle vehicle_;
  vehicle_response::LinearSystem system_;
  vehicle_response::BandOptions band_options_;
  Quantity quantity_ = Quantity::kVerticalProfile;
  std::vector<speeds::BandInfo> bands_;
  std::vector<std::string> names_;
  std::shared_ptr<const SpeedGrid> fixed_;                // a model without creep
  std::optional<vehicle_response::ResponseCache> cache_;  // and its factorisations
  mutable std::mutex mutex_;                              // guards the memos and budgets below
  mutable Budget matrix_budget_, rms_budget_;             // the first three memos; unit_rms_
  mutable SpeedMemo<SpeedGrid> grids_;                    // a model with creep
  mutable SpeedMemo<Eigen::MatrixXd> transfer_;           // a linear model
  mutable SpeedMemo<vehicle_response::FlangeFactors> flange_;  // a model with flange contact
  mutable KeyedMemo<ShapeKey, speeds::ModelResponse> unit_rms_;        // a linear model, per speed and shape
};

// The reference path for the benchmark and the tests: the same model on the same nodes, every
// transfer function built and solved afresh at every node and speed (vehicle_response::SolveDirect,
// eq 2.38), nothing reused. A model with flange contact is solved as VehicleResponseModel solves it.
class DirectResponseModel : public VehicleResponseModel {
 public:
  using VehicleResponseModel::VehicleResponseModel;
  speeds::ModelResponse Evaluate(double speed_mps, const speeds::TrackInput& input) const override;
};

// The speeds stage's view of a roughness input as vehicle_response's spectrum.
vehicle_response::InputSpectrum ToInputSpectrum(const speeds::TrackInput& t);

}  // namespace trackride::pipeline
