add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE flowarrest::sim OpenMP::OpenMP_CXX flowarrest_warnings
    flowarrest_optimise)

add_executable(bench_bootstrap bench_bootstrap.cpp)
target_link_libraries(bench_bootstrap PRIVATE flowarrest::analysis OpenMP::OpenMP_CXX
    flowarrest_warnings flowarrest_optimise)

add_executable(quench_bias quench_bias.cpp)
target_link_libraries(quench_bias PRIVATE flowarrest::sim OpenMP::OpenMP_CXX flowarrest_warnings
    flowarrest_optimise)

add_executable(shear_rheology shear_rheology.cpp)
target_link_libraries(shear_rheology PRIVATE flowarrest::sim OpenMP::OpenMP_CXX flowarrest_warnings
    flowarrest_optimise)

add_executable(region_probe region_probe.cpp)
target_link_libraries(region_probe PRIVATE flowarrest::sim OpenMP::OpenMP_CXX flowarrest_warnings
    flowarrest_optimise)

add_executable(mean_interval_coverage mean_interval_coverage.cpp)
target_link_libraries(mean_interval_coverage PRIVATE flowarrest::analysis GSL::gsl
    flowarrest_warnings flowarrest_optimise)

add_executable(core_to_core core_to_core.cpp)
find_package(Threads REQUIRED)
target_link_libraries(core_to_core PRIVATE Threads::Threads flowarrest_warnings flowarrest_optimise)
