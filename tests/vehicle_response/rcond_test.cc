// RcondEstimate against Eigen's own PartialPivLU::rcond().
#include <cmath>
#include <random>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "vehicle_response/response.h"

namespace trackride::vehicle_response {
namespace {

// The estimate kept between calls gives, bit for bit, what Eigen's rcond() gives, on matrices
// of every kind the sweeps meet: well and badly conditioned, scaled, singular, zero, 1 x 1. One
// estimator serves a whole sequence, as in a sweep, and one made for another size resizes.
TEST(RcondEstimate, GivesWhatEigensRcondGivesOnEveryKindOfMatrix) {
  std::mt19937_64 rng(20261219);
  std::normal_distribution<double> normal;
  std::uniform_int_distribution<int> small(-1, 1);
  RcondEstimate any_size(4);  // meets every size in turn
  for (long n : {1, 2, 3, 5, 8, 13}) {
    RcondEstimate rcond(n);
    Eigen::PartialPivLU<Eigen::MatrixXcd> lu(n);
    for (int trial = 0; trial < 60; ++trial) {
      Eigen::MatrixXcd a(n, n);
      for (long i = 0; i < n; ++i) {
        for (long j = 0; j < n; ++j) a(i, j) = {normal(rng), trial % 3 == 0 ? 0.0 : normal(rng)};
      }
      if (trial % 5 == 1) a.row(0) *= 1e12;                             // badly scaled
      if (trial % 5 == 2 && n > 1) a.col(n - 1) = a.col(0) * 2.0;        // singular
      if (trial % 5 == 3) a = a * a.adjoint() + 1e-9 * Eigen::MatrixXcd::Identity(n, n);  // Hermitian, ill-conditioned
      if (trial % 5 == 4) {  // entries of -1, 0, 1: exact cancellations, where algorithm 5.1 decides
        for (long i = 0; i < n; ++i) {
          for (long j = 0; j < n; ++j) a(i, j) = {1.0 * small(rng), trial % 3 == 0 ? 0.0 : 1.0 * small(rng)};
        }
      }
      if (trial == 58) {  // [[1, 1], [0, 1]] and its like: Hager's ascent stops at 1, algorithm 5.1 finds 5/3
        a.setIdentity();
        a(0, n - 1) += 1;
      }
      if (trial == 59) a.setZero();
      lu.compute(a);
      const double eigen = lu.rcond(), ours = rcond(a, lu), resized = any_size(a, lu);
      EXPECT_TRUE(resized == ours || (std::isnan(resized) && std::isnan(ours))) << n << " x " << n << ", trial " << trial;
      if (std::isnan(eigen)) {  // exactly singular: the solves divide by a zero pivot
        EXPECT_TRUE(std::isnan(ours)) << n << " x " << n << ", trial " << trial;
      } else {
        EXPECT_EQ(ours, eigen) << n << " x " << n << ", trial " << trial;
      }
    }
  }
}

}  // namespace
}  // namespace trackride::vehicle_response
