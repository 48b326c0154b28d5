add_library(flowarrest_sim SHARED
    arrest.cpp
    arrest_run.cpp
    cell.cpp
    cell_driver.cpp
    cell_dynamics.cpp
    contact_model.cpp
    particles.cpp
    neighbor_list.cpp
    forces.cpp
    integrator.cpp
    observables.cpp
    preparation.cpp
    simulation.cpp
    thread_team.cpp
    run_record.cpp
    hdf5_support.cpp
    config_io.cpp
    checkpoint_io.cpp
    run_file.cpp
    xyz_dump.cpp
)
add_library(flowarrest::sim ALIAS flowarrest_sim)
target_include_directories(flowarrest_sim PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>)
# Eigen types appear in the public headers.
target_link_libraries(flowarrest_sim
    PUBLIC Eigen3::Eigen
    PRIVATE OpenMP::OpenMP_CXX flowarrest_warnings flowarrest_optimise)
# HDF5 stays inside the run file's units (hdf5_support, config_io, checkpoint_io, run_file).
target_include_directories(flowarrest_sim SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(flowarrest_sim PRIVATE ${HDF5_DEFINITIONS})
target_link_libraries(flowarrest_sim PRIVATE ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})
