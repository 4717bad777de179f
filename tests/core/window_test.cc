// The data windows: each is the cosine sum its coefficients state, and the names read back.
#include "core/window.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/units.h"

namespace trackride {
namespace {

TEST(Window, IsTheCosineSumOfItsCoefficients) {
  const std::size_t n = 64;
  for (const auto& e : kWindowNames) {
    const CosineSum c = CosineSumOf(e.value);
    const std::vector<double> w = MakeWindow(e.value, n);
    ASSERT_EQ(w.size(), n);
    for (std::size_t j = 0; j < n; ++j) {
      EXPECT_DOUBLE_EQ(w[j], c.a0 - c.a1 * std::cos(2 * kPi * static_cast<double>(j) / n)) << e.name << " j=" << j;
    }
  }
}

TEST(Window, CoefficientsAreThoseOfHarris1978) {
  // w_0 = a0 - a1 and w_{n/2} = a0 + a1: 0 and 1 for Hann, 0.08 and 1 for Hamming.
  EXPECT_EQ(CosineSumOf(Window::kRectangular).a0, 1.0);
  EXPECT_EQ(CosineSumOf(Window::kRectangular).a1, 0.0);
  EXPECT_EQ(CosineSumOf(Window::kHann).a0, 0.5);
  EXPECT_EQ(CosineSumOf(Window::kHann).a1, 0.5);
  EXPECT_NEAR(CosineSumOf(Window::kHamming).a0, 0.54, 1e-15);
  EXPECT_NEAR(CosineSumOf(Window::kHamming).a1, 0.46, 1e-15);
  EXPECT_EQ(MakeWindow(Window::kRectangular, 8), std::vector<double>(8, 1.0));
  EXPECT_NEAR(MakeWindow(Window::kHamming, 8)[0], 0.08, 1e-15);
  EXPECT_NEAR(MakeWindow(Window::kHann, 8)[4], 1.0, 1e-15);
}

TEST(Window, NamesReadBackAndAnUnknownOneIsNone) {
  for (const auto& e : kWindowNames) EXPECT_EQ(ParseWindow(WindowName(e.value)), e.value);
  EXPECT_FALSE(ParseWindow("kaiser").has_value());
  EXPECT_EQ(AllWindowNames(), "rectangular | hann | hamming");
}

}  // namespace
}  // namespace trackride
