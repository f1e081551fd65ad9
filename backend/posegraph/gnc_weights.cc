#include "backend/posegraph/gnc_weights.h"

#include "frontend/geometry/angle.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace stripeslam {
namespace {

// TLS weights are treated as binary once mu is this large.
constexpr double kTlsMaxMu = 1e6;

double ChiSquaredCdf(double x, int dof) {
  if (x <= 0) return 0.0;
  switch (dof) {
    case 1:
      return std::erf(std::sqrt(x / 2));
    case 2:
      return 1.0 - std::exp(-x / 2);
    case 3:
      return std::erf(std::sqrt(x / 2)) -
             std::sqrt(2 * x / kPi) * std::exp(-x / 2);
    default:
      throw std::invalid_argument("ChiSquaredQuantile: dof must be 1, 2 or 3");
  }
}

}  // namespace

double GncInitialMu(GncKernel kernel, double max_r2, double c2) {
  switch (kernel) {
    case GncKernel::kTruncatedLeastSquares:
      // Convex when 2 max_r2 <= c2 (1 + 1/mu); at least a tiny positive mu.
      return 2 * max_r2 > c2 ? std::max(c2 / (2 * max_r2 - c2), 1e-8) : 1.0;
    case GncKernel::kGemanMcClure:
      return std::max(2 * max_r2 / c2, 1.0);
  }
  return 1.0;
}

double GncNextMu(GncKernel kernel, double mu, double factor) {
  return kernel == GncKernel::kTruncatedLeastSquares
             ? std::min(mu * factor, kTlsMaxMu)
             : std::max(mu / factor, 1.0);
}

bool GncReachedKernel(GncKernel kernel, double mu) {
  return kernel == GncKernel::kTruncatedLeastSquares ? mu >= kTlsMaxMu
                                                     : mu <= 1.0;
}

double GncWeight(GncKernel kernel, double r2, double c2, double mu) {
  switch (kernel) {
    case GncKernel::kTruncatedLeastSquares: {
      if (r2 <= mu / (mu + 1) * c2) return 1.0;
      if (r2 >= (mu + 1) / mu * c2) return 0.0;
      return std::clamp(std::sqrt(c2 * mu * (mu + 1) / r2) - mu, 0.0, 1.0);
    }
    case GncKernel::kGemanMcClure: {
      const double a = mu * c2 / (r2 + mu * c2);
      return a * a;
    }
  }
  return 1.0;
}

double ChiSquaredQuantile(double probability, int dof) {
  if (!(probability > 0 && probability < 1)) {
    throw std::invalid_argument("ChiSquaredQuantile: probability " +
                                std::to_string(probability) +
                                " is not in (0, 1)");
  }
  double low = 0, high = 1;
  while (ChiSquaredCdf(high, dof) < probability) high *= 2;
  for (int k = 0; k < 200 && high - low > 1e-12 * high; ++k) {
    const double mid = 0.5 * (low + high);
    (ChiSquaredCdf(mid, dof) < probability ? low : high) = mid;
  }
  return 0.5 * (low + high);
}

}  // namespace stripeslam
