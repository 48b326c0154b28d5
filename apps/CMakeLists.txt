find_package(Boost 1.74 REQUIRED COMPONENTS program_options)

add_library(flowarrest_cli STATIC cli.cpp output_table.cpp table_io.cpp)
target_include_directories(flowarrest_cli PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
target_link_libraries(flowarrest_cli PUBLIC Boost::program_options
    PRIVATE flowarrest_warnings flowarrest_optimise)

# simulate's options (also used by the tests and the scene fuzzer).
add_library(flowarrest_simulate_options STATIC simulate_options.cpp)
target_link_libraries(flowarrest_simulate_options PUBLIC flowarrest::sim flowarrest_cli
    PRIVATE flowarrest_warnings flowarrest_optimise)

add_executable(postprocess postprocess.cpp postprocess_commands.cpp)
target_link_libraries(postprocess PRIVATE flowarrest::analysis flowarrest::sim flowarrest_cli
    flowarrest_warnings flowarrest_optimise)

add_executable(simulate simulate.cpp)
target_link_libraries(simulate PRIVATE flowarrest_simulate_options OpenMP::OpenMP_CXX
    flowarrest_warnings flowarrest_optimise)

add_executable(tabulate tabulate.cpp)
target_link_libraries(tabulate PRIVATE flowarrest::analysis flowarrest_cli flowarrest_warnings
    flowarrest_optimise)

# The version header names the commit; it is regenerated before these are compiled.
add_dependencies(postprocess flowarrest_version)
add_dependencies(simulate flowarrest_version)
add_dependencies(tabulate flowarrest_version)
