#include "analysis/gsl_support.hpp"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_sf_erf.h>

#include <algorithm>
#include <cmath>
#include <memory>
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

bool brent_root(const std::function<double(double)>& f, double lo, double hi, double abs_tolerance,
                double rel_tolerance, double& root) {
    init_gsl();
    auto call = [](double x, void* params) {
        return (*static_cast<const std::function<double(double)>*>(params))(x);
    };
    gsl_function g{call, const_cast<std::function<double(double)>*>(&f)};
    std::unique_ptr<gsl_root_fsolver, decltype(&gsl_root_fsolver_free)> solver(
        gsl_root_fsolver_alloc(gsl_root_fsolver_brent), &gsl_root_fsolver_free);
    if (!solver || gsl_root_fsolver_set(solver.get(), &g, std::min(lo, hi), std::max(lo, hi)) !=
                       GSL_SUCCESS)
        return false;
    for (int it = 0; it < 100; ++it) {
        if (gsl_root_fsolver_iterate(solver.get()) != GSL_SUCCESS)
            return false;
        if (gsl_root_test_interval(gsl_root_fsolver_x_lower(solver.get()),
                                   gsl_root_fsolver_x_upper(solver.get()), abs_tolerance,
                                   rel_tolerance) == GSL_SUCCESS)
            break;
    }
    root = gsl_root_fsolver_root(solver.get());
    return std::isfinite(root);
}

} // namespace flowarrest::analysis::detail
