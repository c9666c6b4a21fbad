find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(isph_unit_tests
  test_kernel.cpp
  test_neighbours.cpp
  test_case_config.cpp
  test_geometry.cpp
  test_operators.cpp
  test_analytical.cpp
  test_gnn_inference.cpp
  test_linear_solvers.cpp
  test_coarse_correction.cpp
  test_wall_wetness.cpp
  test_surface_blend.cpp
  test_ppe_assembly.cpp
  test_ppe_layout.cpp
  test_shifting.cpp
  test_free_surface_quadrants.cpp
  test_wall_mirror.cpp
  test_wall_rows.cpp
  test_wall_contact.cpp
)
target_link_libraries(isph_unit_tests PRIVATE isph_core GTest::gtest_main)
gtest_discover_tests(isph_unit_tests)

add_executable(isph_physics_tests
  test_still_water.cpp
  test_dam_break.cpp
  test_wave_cases.cpp
  test_dataset.cpp
  test_pressure_modes.cpp
  test_pressure_noise.cpp
)
target_link_libraries(isph_physics_tests PRIVATE isph_core GTest::gtest_main)
target_compile_definitions(isph_physics_tests PRIVATE
  ISPH_REFERENCE_DIR="${CMAKE_SOURCE_DIR}/../shared/reference"
  ISPH_CASES_DIR="${CMAKE_SOURCE_DIR}/cases")
gtest_discover_tests(isph_physics_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# Links libtorch: the trainer's pieces.
add_executable(isph_learn_tests test_learn.cpp)
target_link_libraries(isph_learn_tests PRIVATE isph_learn GTest::gtest_main)
target_compile_definitions(isph_learn_tests PRIVATE ISPH_CASES_DIR="${CMAKE_SOURCE_DIR}/cases")
gtest_discover_tests(isph_learn_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
# After the discovered tests' own include files: their run times, for the schedule.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/test_costs.cmake)

add_test(NAME cli_bad_input COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.sh $<TARGET_FILE:isph> ${CMAKE_SOURCE_DIR}/cases)
add_test(NAME cli_generate_default_dx COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_generate_default_dx.sh $<TARGET_FILE:isph> ${CMAKE_SOURCE_DIR}/cases)
add_test(NAME cli_resume COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_resume.sh $<TARGET_FILE:isph> ${CMAKE_SOURCE_DIR}/cases)
set_tests_properties(cli_resume PROPERTIES TIMEOUT 600)
add_test(NAME cli_generalisation COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_generalisation.sh $<TARGET_FILE:isph> ${CMAKE_SOURCE_DIR}/cases)
set_tests_properties(cli_generalisation PROPERTIES TIMEOUT 600)
add_test(NAME cli_generate_train COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_generate_train.sh $<TARGET_FILE:isph> ${CMAKE_SOURCE_DIR}/cases ${CMAKE_SOURCE_DIR}/tools)
set_tests_properties(cli_generate_train PROPERTIES TIMEOUT 600 COST 24)
add_test(NAME cli_train_several COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_train_several.sh $<TARGET_FILE:isph> ${CMAKE_SOURCE_DIR}/cases)
set_tests_properties(cli_train_several PROPERTIES TIMEOUT 600)
add_test(NAME cli_validation_report COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_validation_report.sh ${CMAKE_SOURCE_DIR}/tools $<TARGET_FILE:isph>)
# The longest test: started first, beside the others (the others' costs: test_costs.cmake).
set_tests_properties(cli_validation_report PROPERTIES TIMEOUT 900 COST 10000)
add_test(NAME tools_gauge_error_bands COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_gauge_error_bands.sh ${CMAKE_SOURCE_DIR}/tools)
add_test(NAME tools_sloshing_nonlinear COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_sloshing_nonlinear.sh ${CMAKE_SOURCE_DIR}/tools ${CMAKE_SOURCE_DIR}/cases $<TARGET_FILE:isph>)
add_test(NAME tools_sloshing_modes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools_sloshing_modes.sh ${CMAKE_SOURCE_DIR}/tools ${CMAKE_SOURCE_DIR}/cases $<TARGET_FILE:isph>)
add_test(NAME sloshing_nonlinear_solution COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sloshing_nonlinear_solution.sh $<TARGET_FILE:isph> ${CMAKE_SOURCE_DIR}/cases ${CMAKE_SOURCE_DIR}/tools)
set_tests_properties(sloshing_nonlinear_solution PROPERTIES COST 60)
