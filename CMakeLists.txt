cmake_minimum_required(VERSION 3.25)
project(flowarrest VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# Binaries find the project's shared libraries without LD_LIBRARY_PATH.
set(CMAKE_BUILD_RPATH ${CMAKE_BINARY_DIR}/lib)

option(FLOWARREST_WERROR "Treat warnings as errors (CI)" OFF)
option(FLOWARREST_NATIVE "Optimise for the build machine (-march=native)" ON)
# The widest vectors GCC may use (-mprefer-vector-width): empty = the target's choice (512 bits
# on an AVX-512 machine). 256 trades 4-5% of one thread's speed for 4-7% on two threads
# on the development machine (docs/performance.md, "Two threads on this machine").
set(FLOWARREST_VECTOR_WIDTH "" CACHE STRING "Preferred vector width in bits (empty, 128, 256 or 512)")
if(NOT FLOWARREST_VECTOR_WIDTH MATCHES "^(|128|256|512)$")
    message(FATAL_ERROR "FLOWARREST_VECTOR_WIDTH must be empty, 128, 256 or 512 (got '${FLOWARREST_VECTOR_WIDTH}')")
endif()
# -DFLOWARREST_SANITIZE=address,undefined (any list -fsanitize= accepts): every target is
# built and linked with it; UBSan reports are fatal so that a test fails on one.
set(FLOWARREST_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined (empty: none)")
if(FLOWARREST_SANITIZE)
    add_compile_options(-fsanitize=${FLOWARREST_SANITIZE} -fno-omit-frame-pointer
                        -fno-sanitize-recover=all)
    add_link_options(-fsanitize=${FLOWARREST_SANITIZE})
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(GSL REQUIRED)
find_package(NLopt REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS CXX)

# One place for warnings; every project target links it.
add_library(flowarrest_warnings INTERFACE)
target_compile_options(flowarrest_warnings INTERFACE
    -Wall -Wextra -Wshadow -Wconversion -Wsign-conversion -Wdouble-promotion
    $<$<BOOL:${FLOWARREST_WERROR}>:-Werror>)

# Release flags: no -ffast-math, and no contraction of a*b+c into FMA, so that results stay
# IEEE and bit-identical for any thread count. (Not necessarily the same with and without
# -march=native: Eigen's vectorised products use FMA instructions where the target has them.)
# -fno-math-errno: sqrt need not set errno (nothing reads it), which lets the contact kernel's
# loop vectorise; it changes no result.
add_library(flowarrest_optimise INTERFACE)
target_compile_options(flowarrest_optimise INTERFACE
    -ffp-contract=off -fno-math-errno
    $<$<CONFIG:Release>:-O3>
    $<$<AND:$<CONFIG:Release>,$<BOOL:${FLOWARREST_NATIVE}>>:-march=native>
    $<$<BOOL:${FLOWARREST_VECTOR_WIDTH}>:-mprefer-vector-width=${FLOWARREST_VECTOR_WIDTH}>)

set(flowarrest_version_args -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DINPUT=${PROJECT_SOURCE_DIR}/common/version.hpp.in
    -DOUTPUT=${CMAKE_BINARY_DIR}/generated/common/version.hpp -DPROJECT_VERSION=${PROJECT_VERSION})
execute_process(COMMAND ${CMAKE_COMMAND} ${flowarrest_version_args}
                -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake)
# Again at every build, so a commit after configuring is still the one recorded.
add_custom_target(flowarrest_version ALL
    COMMAND ${CMAKE_COMMAND} ${flowarrest_version_args} -P ${PROJECT_SOURCE_DIR}/cmake/version.cmake
    BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/common/version.hpp
    COMMENT "Recording the git commit in version.hpp")

add_subdirectory(sim)
add_subdirectory(analysis)
add_subdirectory(apps)
add_subdirectory(bench)


include(CTest)
if(BUILD_TESTING)
    find_package(GTest REQUIRED)
    add_subdirectory(tests)
endif()
