add_library(flowarrest_analysis SHARED
    fit_status.cpp
    lognormal.cpp
    survival.cpp
    bootstrap.cpp
    divergence_fit.cpp
    model_comparison.cpp
    two_sample.cpp
    campaign.cpp
    gsl_support.cpp
    boundary.cpp
)
add_library(flowarrest::analysis ALIAS flowarrest_analysis)
target_include_directories(flowarrest_analysis PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
# GSL and NLopt stay inside the .cpp files; no third-party type appears in the headers.
target_link_libraries(flowarrest_analysis
    PRIVATE GSL::gsl NLopt::nlopt OpenMP::OpenMP_CXX flowarrest_warnings flowarrest_optimise)
