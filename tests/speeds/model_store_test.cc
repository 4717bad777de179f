// The models' memos and the model store: a model shared by classes, threads and survey runs
// gives the bits a fresh model gives, whatever was asked of it before and by whom; the store
// keys a model by its file's content, path and bands.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <unistd.h>

#include "core/error.h"
#include "core/units.h"
#include "pipeline/model_store.h"
#include "pipeline/vehicle_model.h"
#include "vehicle_response/catalogue.h"

namespace trackride::pipeline {
namespace {

namespace fs = std::filesystem;
namespace vr = vehicle_response;

void ExpectSame(const speeds::ModelResponse& x, const speeds::ModelResponse& y) {
  ASSERT_EQ(x.unstable_hz, y.unstable_hz);
  ASSERT_EQ(x.outputs.size(), y.outputs.size());
  for (std::size_t o = 0; o < x.outputs.size(); ++o) {
    EXPECT_EQ(x.outputs[o].band_rms, y.outputs[o].band_rms) << "output " << o;
    EXPECT_EQ(x.outputs[o].total_rms, y.outputs[o].total_rms) << "output " << o;
  }
}

std::vector<speeds::TrackInput> Inputs(Quantity q) {
  std::vector<speeds::TrackInput> r;
  const bool vertical = q == Quantity::kVerticalProfile;
  for (double a : {1.0, 3.0, 0.2}) {
    for (double n : {2.0, 3.5}) r.push_back({.quantity = q, .a = a * (vertical ? 5e-8 : 2e-6), .n = vertical ? n + 1 : n});
  }
  r.push_back({.quantity = q, .law = RoughnessLaw::kBroken, .a = vertical ? 5e-8 : 2e-6, .n = 2, .break_cpm = 0.3});
  return r;
}

// A linear model, a model with creep (unstable above its critical speed) and models with
// flange contact, as the speeds stage builds them.
constexpr const char* kModels[] = {"gondola_car", "unit_train_cab_lateral", "pair_of_wheels", "wheelset"};

TEST(SharedModel, TwoThreadsAskingInTurnGiveWhatAFreshModelGives) {
  const std::vector<double> mph{2.0, 2.01, 7.25, 7.5, 15.0, 24.5, 26.0, 31.75};
  for (const char* name : kModels) {
    SCOPED_TRACE(name);
    const vr::Vehicle v = vr::LoadVehicle(name);
    const VehicleResponseModel shared(v, vr::BandOptions{});
    const std::vector<speeds::TrackInput> inputs = Inputs(shared.input_quantity());
    // Two classes of the model searched on two threads: the same speeds in opposite orders,
    // each input several times.
    std::vector<speeds::ModelResponse> a(mph.size() * inputs.size()), b(a.size());
    std::thread t1([&] {
      for (std::size_t i = 0; i < a.size(); ++i) a[i] = shared.Evaluate(MphToMps(mph[i % mph.size()]), inputs[i / mph.size()]);
    });
    std::thread t2([&] {
      for (std::size_t j = b.size(); j-- > 0;) b[j] = shared.Evaluate(MphToMps(mph[j % mph.size()]), inputs[j / mph.size()]);
    });
    t1.join();
    t2.join();
    EXPECT_GT(shared.memo_bytes(), 0u);
    for (std::size_t i = 0; i < a.size(); ++i) {
      SCOPED_TRACE(i);
      // Each answer against a model that has been asked nothing else.
      const VehicleResponseModel fresh(v, vr::BandOptions{});
      const speeds::ModelResponse f = fresh.Evaluate(MphToMps(mph[i % mph.size()]), inputs[i / mph.size()]);
      ExpectSame(a[i], f);
      ExpectSame(b[i], f);
    }
  }
}

// A linear model's rms is proportional to sqrt(A) (eq 2.63 is linear in S_u = A x shape): 4 A
// gives exactly twice the rms of A (x4 and x2 are exact in binary); a different n is a different
// shape, not a scaled one. The model keeps each speed and shape's rms at A = 1 and scales it;
// TwoThreads... checks that the answer does not depend on what was asked before, ReferencePath
// checks it against band rms solved afresh at each A.
TEST(SharedModel, ALinearModelsRmsScalesAsTheRootOfA) {
  for (const char* name : {"gondola_car", "two_axle_car", "unit_train_cab_lateral"}) {
    SCOPED_TRACE(name);
    const VehicleResponseModel model(vr::LoadVehicle(name), vr::BandOptions{});
    ASSERT_TRUE(model.linear());
    const bool vertical = model.input_quantity() == Quantity::kVerticalProfile;
    const speeds::TrackInput base{.quantity = model.input_quantity(), .a = vertical ? 5e-8 : 2e-6, .n = vertical ? 4.0 : 2.0};
    speeds::TrackInput four = base;
    four.a = 4 * base.a;
    speeds::TrackInput other_n = base;
    other_n.n = base.n + 0.5;
    for (double mph : {4.0, 12.5, 21.0}) {
      const double v = MphToMps(mph);
      const speeds::ModelResponse r4 = model.Evaluate(v, four), r1 = model.Evaluate(v, base),
                                  rn = model.Evaluate(v, other_n);
      ASSERT_FALSE(r1.outputs.empty());
      for (std::size_t o = 0; o < r1.outputs.size(); ++o) {
        for (std::size_t b = 0; b < r1.outputs[o].band_rms.size(); ++b) {
          EXPECT_EQ(r4.outputs[o].band_rms[b], 2 * r1.outputs[o].band_rms[b]) << "output " << o << " band " << b;
        }
        EXPECT_EQ(r4.outputs[o].total_rms, 2 * r1.outputs[o].total_rms);
        EXPECT_NE(rn.outputs[o].total_rms, r1.outputs[o].total_rms);
      }
    }
  }
}

TEST(SharedModel, AFullMemoComputesTheSameBits) {
  for (const char* name : kModels) {
    SCOPED_TRACE(name);
    const vr::Vehicle v = vr::LoadVehicle(name);
    const VehicleResponseModel kept(v, vr::BandOptions{}), none(v, vr::BandOptions{}, MphToMps(2), 0);
    for (const speeds::TrackInput& t : Inputs(kept.input_quantity())) {
      for (double mph : {3.0, 12.5, 12.5, 28.0}) ExpectSame(kept.Evaluate(MphToMps(mph), t), none.Evaluate(MphToMps(mph), t));
    }
    EXPECT_EQ(none.memo_bytes(), 0u);
    EXPECT_LE(kept.memo_bytes(), VehicleResponseModel::kDefaultMemoBudgetBytes);
  }
}

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ModelStore, SameContentSameModelEditedFileANewOne) {
  const fs::path dir = fs::temp_directory_path() / ("trackride-model-store-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "car.toml";
  const std::string text = Slurp(fs::path(vr::CatalogueDir()) / "two_axle_car.toml");
  std::ofstream(file, std::ios::binary) << text;
  ModelStore store;
  const vr::BandOptions bands{.lo_hz = 1, .hi_hz = 20, .points_per_band = 16};
  const auto first = store.Get(vr::ReadVehicleSource(file.string()), bands);
  const auto again = store.Get(vr::ReadVehicleSource(file.string()), bands);
  EXPECT_EQ(first.get(), again.get());
  EXPECT_EQ(store.size(), 1u);
  // Other bands: another model.
  const auto other_bands = store.Get(vr::ReadVehicleSource(file.string()), {.lo_hz = 1, .hi_hz = 20, .points_per_band = 32});
  EXPECT_NE(other_bands.get(), first.get());
  // The file edited (a comment added): other bytes, a new model.
  std::string edited = text;
  edited += "\n# edited\n";
  std::ofstream(file, std::ios::binary | std::ios::trunc) << edited;
  const auto after = store.Get(vr::ReadVehicleSource(file.string()), bands);
  EXPECT_NE(after.get(), first.get());
  EXPECT_EQ(store.size(), 3u);
  // The same bytes under another name: another model (it names its file in messages).
  const fs::path copy = dir / "copy.toml";
  fs::copy_file(file, copy);
  const auto copied = store.Get(vr::ReadVehicleSource(copy.string()), bands);
  EXPECT_NE(copied.get(), after.get());
  EXPECT_EQ(copied->vehicle_data().file, copy.string());
  fs::remove_all(dir);
}

TEST(ModelStore, ReadsTheBytesProvenanceNames) {
  for (const std::string name : {"two_axle_car", "pair_of_wheels"}) {
    const vr::VehicleSource s = vr::ReadVehicleSource(name);
    const InputFile f = vr::VehicleInputFile(name);
    EXPECT_EQ(s.file.path, f.path);
    EXPECT_EQ(s.file.sha256, f.sha256);
    EXPECT_EQ(vr::ParseVehicleToml(s.text, s.file.path).file, vr::LoadVehicle(name).file);
  }
  EXPECT_THROW(vr::ReadVehicleSource("no_such_vehicle"), InputError);
}

TEST(ModelStore, HoldsAtMostItsBoundAndKeepsWhatIsInUse) {
  ModelStore store(2);
  const vr::BandOptions bands{};
  const auto get = [&](const std::string& name) { return store.Get(vr::ReadVehicleSource(name), bands); };
  const auto a = get("two_axle_car");
  const auto b = get("two_axle_locomotive");
  EXPECT_EQ(get("two_axle_car").get(), a.get());  // now the most recently used
  const auto c = get("suspensionless_vehicle");
  EXPECT_EQ(store.size(), 2u);
  EXPECT_EQ(get("two_axle_car").get(), a.get());       // kept
  EXPECT_NE(get("two_axle_locomotive").get(), b.get());  // went first, built again
  // A model evicted while in use still answers.
  EXPECT_FALSE(b->Evaluate(MphToMps(10), {.quantity = Quantity::kVerticalProfile, .a = 5e-8, .n = 4}).outputs.empty());
}

}  // namespace
}  // namespace trackride::pipeline
