find_package(GTest REQUIRED)
find_package(PNG REQUIRED)  # the report tests decode the PNGs they draw
include(GoogleTest)
# One test executable per module folder: tests/<module>/*_test.cpp.
function(lpvfe_module_tests module)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${module}_tests ${sources})
  target_link_libraries(${module}_tests PRIVATE ${ARGN} GTest::gtest_main GTest::gmock)
  target_include_directories(${module}_tests PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${module}_tests PRIVATE
    LPVFE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" LPVFE_CLI="$<TARGET_FILE:lpvfe>")
  if(module STREQUAL "cli")
    add_dependencies(${module}_tests lpvfe)  # the CLI tests run the built executable
  endif()
  gtest_discover_tests(${module}_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

lpvfe_module_tests(vehicle lpvfe_vehicle)
lpvfe_module_tests(lti lpvfe_lti)
lpvfe_module_tests(lmi lpvfe_lmi lpvfe_lti)
lpvfe_module_tests(lpv lpvfe_lpv)
lpvfe_module_tests(estimation lpvfe_estimation lpvfe_sim lpvfe_lpv)
lpvfe_module_tests(io lpvfe_io)
lpvfe_module_tests(ident lpvfe_ident lpvfe_sim)  # the calibration tests simulate a healthy drive
lpvfe_module_tests(sim lpvfe_sim lpvfe_lpv)  # lpv: the tests design observers for their logs
lpvfe_module_tests(codegen lpvfe_codegen lpvfe_sim lpvfe_lpv)
lpvfe_module_tests(report lpvfe_report PNG::PNG)
lpvfe_module_tests(control lpvfe_control lpvfe_lpv)  # lpv: the closed-loop tests design an observer
lpvfe_module_tests(stress lpvfe_stress)
lpvfe_module_tests(campaign lpvfe_campaign lpvfe_report nlohmann_json::nlohmann_json)
if(TARGET campaign_tests)
  add_dependencies(campaign_tests lpvfe)  # the bad-file and MPI tests run the built executable
  find_program(LPVFE_MPIRUN NAMES mpirun mpiexec)
  target_compile_definitions(campaign_tests PRIVATE LPVFE_MPIRUN="$<IF:$<BOOL:${LPVFE_MPIRUN}>,${LPVFE_MPIRUN},>"
                                                    LPVFE_WITH_MPI=$<BOOL:${LPVFE_MPI}>)
endif()
lpvfe_module_tests(workflow lpvfe_workflow_design lpvfe_workflow)
if(TARGET workflow_tests)
  add_dependencies(workflow_tests lpvfe)  # a summary is compared with what the built CLI prints
endif()
lpvfe_module_tests(cli lpvfe_io nlohmann_json::nlohmann_json PNG::PNG)
lpvfe_module_tests(licensing)  # reads the source tree and the configure-time link listing
if(TARGET licensing_tests)
  target_compile_definitions(licensing_tests PRIVATE LPVFE_BUILD_DIR="${CMAKE_BINARY_DIR}")
endif()
add_subdirectory(install)  # cmake --install, the moved prefix, examples/consumer (docs/install.md)
