#pragma once

namespace stripeslam {

// Graduated Non-Convexity (Yang, Antonante, Tzoumas, Carlone, RA-L 2020):
// robust weights for residuals r^2 (a chi2, e^T information e) against a
// threshold c^2, relaxed by a control parameter mu that the caller moves
// from the convex end towards the robust kernel.
enum class GncKernel {
  // Truncated least squares: weight 1 inside c^2, 0 outside; mu grows from
  // ~0 (convex) to infinity (the binary kernel).
  kTruncatedLeastSquares,
  // Geman-McClure with scale c: mu shrinks from large (convex) to 1.
  kGemanMcClure,
};

// The first mu: the one that makes the surrogate convex for every residual
// up to `max_r2`.
double GncInitialMu(GncKernel kernel, double max_r2, double c2);

// One step of the schedule (TLS: mu * factor; GM: max(mu / factor, 1)).
double GncNextMu(GncKernel kernel, double mu, double factor);

// True once mu has reached the kernel itself (GM: mu == 1; TLS: large).
bool GncReachedKernel(GncKernel kernel, double mu);

// The weight in [0, 1] of a residual r^2 at control parameter mu.
double GncWeight(GncKernel kernel, double r2, double c2, double mu);

// The quantile of the chi-squared distribution with `dof` degrees of freedom
// (1, 2 or 3) at `probability` in (0, 1), by bisection on the closed-form CDF.
double ChiSquaredQuantile(double probability, int dof);

}  // namespace stripeslam
