# One executable per test file; every GoogleTest case becomes its own ctest entry.
include(GoogleTest)

function(flowarrest_test name source)
    add_executable(${name} ${source} ${ARGN})
    target_link_libraries(${name} PRIVATE flowarrest::sim GTest::gtest GTest::gtest_main
        OpenMP::OpenMP_CXX flowarrest_warnings flowarrest_optimise)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    # Passive waiting: ctest runs tests side by side on 2 cores, and spinning OpenMP
    # threads would then steal each other's time slices.
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
        PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
endfunction()

add_library(flowarrest_test_support STATIC support/reference_forces.cpp support/scenes.cpp)
target_link_libraries(flowarrest_test_support PUBLIC flowarrest::sim
    PRIVATE flowarrest_warnings flowarrest_optimise)
target_include_directories(flowarrest_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

foreach(t contact_model cell neighbor_list particles simulation cell_dynamics arrest integrator thread_team)
    flowarrest_test(${t}_test sim/${t}_test.cpp)
    target_link_libraries(${t}_test PRIVATE flowarrest_test_support)
endforeach()
foreach(t collision conservation skewed_cell determinism stress_control checkpoint)
    flowarrest_test(${t}_test physics/${t}_test.cpp)
    target_link_libraries(${t}_test PRIVATE flowarrest_test_support)
endforeach()
# Issue 12's cross-check against LAMMPS: the bench scene (bench/standard_scene.hpp) and the
# LAMMPS reference values (tests/data/lammps_rheology.tsv).
flowarrest_test(lammps_rheology_test physics/lammps_rheology_test.cpp)
target_compile_definitions(lammps_rheology_test PRIVATE
    FLOWARREST_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
# The checkpoint test edits a run file to look like one written by an older version.
target_include_directories(checkpoint_test SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(checkpoint_test PRIVATE ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})

# Statistics: the analysis library alone (it does not depend on the simulation).
function(flowarrest_analysis_test name)
    add_executable(${name} analysis/${name}.cpp)
    target_link_libraries(${name} PRIVATE flowarrest::analysis GTest::gtest GTest::gtest_main
        OpenMP::OpenMP_CXX flowarrest_warnings flowarrest_optimise)
    target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(${name} PRIVATE
        FLOWARREST_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
        PROPERTIES TIMEOUT 600 ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
endfunction()
foreach(t lognormal_test survival_test bootstrap_test divergence_fit_test
        model_comparison_test two_sample_test campaign_test boundary_test)
    flowarrest_analysis_test(${t})
endforeach()

# The executables as a user runs them.
add_executable(postprocess_cli_test cli/postprocess_cli_test.cpp)
target_link_libraries(postprocess_cli_test PRIVATE GTest::gtest GTest::gtest_main flowarrest_warnings)
target_compile_definitions(postprocess_cli_test PRIVATE POSTPROCESS_BIN="$<TARGET_FILE:postprocess>"
    TABULATE_BIN="$<TARGET_FILE:tabulate>")
target_include_directories(postprocess_cli_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(postprocess_cli_test postprocess tabulate)
gtest_discover_tests(postprocess_cli_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(simulate_cli_test cli/simulate_cli_test.cpp)
target_link_libraries(simulate_cli_test PRIVATE flowarrest::sim GTest::gtest GTest::gtest_main flowarrest_warnings)
target_compile_definitions(simulate_cli_test PRIVATE SIMULATE_BIN="$<TARGET_FILE:simulate>")
target_include_directories(simulate_cli_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(simulate_cli_test simulate)
gtest_discover_tests(simulate_cli_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Issue 15: SIGKILL at random moments (simulate, postprocess --out, tabulate --out).
add_executable(kill_test cli/kill_test.cpp)
target_link_libraries(kill_test PRIVATE flowarrest::sim GTest::gtest GTest::gtest_main flowarrest_warnings)
target_compile_definitions(kill_test PRIVATE SIMULATE_BIN="$<TARGET_FILE:simulate>"
                           POSTPROCESS_BIN="$<TARGET_FILE:postprocess>" TABULATE_BIN="$<TARGET_FILE:tabulate>")
target_include_directories(kill_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(kill_test simulate postprocess tabulate)
gtest_discover_tests(kill_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Issue 15: truncated, zeroed, foreign run files; a full disk during a checkpoint.
add_executable(corrupt_files_test cli/corrupt_files_test.cpp)
target_link_libraries(corrupt_files_test PRIVATE flowarrest::sim GTest::gtest GTest::gtest_main flowarrest_warnings)
target_compile_definitions(corrupt_files_test PRIVATE SIMULATE_BIN="$<TARGET_FILE:simulate>"
                           POSTPROCESS_BIN="$<TARGET_FILE:postprocess>"
                           TABULATE_BIN="$<TARGET_FILE:tabulate>"
                           FUZZ_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/fuzz")
target_include_directories(corrupt_files_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(corrupt_files_test simulate postprocess tabulate)
gtest_discover_tests(corrupt_files_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
target_include_directories(corrupt_files_test SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(corrupt_files_test PRIVATE ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})

# The adaptive campaign's driver (repro/campaign.sh) on a tiny budget.
add_test(NAME CampaignDriver.PlansRunsLogsAndResumes
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/campaign_driver_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE_DIR:simulate>)
set_tests_properties(CampaignDriver.PlansRunsLogsAndResumes PROPERTIES TIMEOUT 600)
# make -C repro PRESET=fast: the preset reaches every run and its own output directory.
add_test(NAME ReproPreset.EveryRunOfTheScaleGetsThePreset
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/repro_preset_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE_DIR:simulate>)
set_tests_properties(ReproPreset.EveryRunOfTheScaleGetsThePreset PROPERTIES TIMEOUT 300)
# repro/flow_state.sh (the late flow state and the collapse time) on synthetic runs.
add_test(NAME FlowState.KnownSlopePeakAndSettleOfASyntheticRun
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/flow_state_test.sh ${PROJECT_SOURCE_DIR}
                 $<TARGET_FILE_DIR:simulate>)
set_tests_properties(FlowState.KnownSlopePeakAndSettleOfASyntheticRun PROPERTIES TIMEOUT 60)
# repro/pool_records.sh (several files of records into one, one record per run).
add_test(NAME PoolRecords.OneRecordPerRunTheLongestFirst
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/pool_records_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(PoolRecords.OneRecordPerRunTheLongestFirst PROPERTIES TIMEOUT 60)
