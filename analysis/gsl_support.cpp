#include "analysis/gsl_support.hpp"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_sf_erf.h>

#include <cmath>
#include <mutex>
#include <numbers>

namespace flowarrest::analysis::detail {

void init_gsl() {
    static std::once_flag once;
    std::call_once(once, [] { gsl_set_error_handler_off(); });
}

double log_normal_sf(double z) { return std::log(0.5) + gsl_sf_log_erfc(z / std::numbers::sqrt2); }

double normal_hazard(double z) { return gsl_sf_hazard(z); }

double normal_cdf(double z) { return gsl_cdf_ugaussian_P(z); }

double normal_quantile(double p) { return gsl_cdf_ugaussian_Pinv(p); }

} // namespace flowarrest::analysis::detail
