#pragma once
// Private to the analysis library: GSL is set up once (error handler off, so that GSL reports
// through return codes instead of aborting) and special functions used by several fits.
#include <functional>

namespace flowarrest::analysis::detail {

// Turns the GSL error handler off; safe to call from every entry point, does it once.
void init_gsl();

// log of the standard normal survival function Q(z) = P(Z > z), accurate for large z.
double log_normal_sf(double z);
// Inverse Mills ratio phi(z) / Q(z), accurate for large z.
double normal_hazard(double z);
// Standard normal cdf and its inverse.
double normal_cdf(double z);
double normal_quantile(double p);

// A root of f in [lo, hi], where f(lo) and f(hi) have opposite signs, by Brent's method until
// the bracket passes gsl_root_test_interval(abs_tolerance, rel_tolerance). Returns false when GSL fails or the root is not finite. The
// profile-likelihood limits of the log-normal mean and of the logistic boundary use it.
bool brent_root(const std::function<double(double)>& f, double lo, double hi, double abs_tolerance,
                double rel_tolerance, double& root);

} // namespace flowarrest::analysis::detail
