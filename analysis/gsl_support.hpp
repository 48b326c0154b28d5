#pragma once
// Private to the analysis library: GSL is set up once (error handler off, so that GSL reports
// through return codes instead of aborting) and special functions used by several fits.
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

} // namespace flowarrest::analysis::detail
