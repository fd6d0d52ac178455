cmake_minimum_required(VERSION 3.22)
project(lpvfe VERSION 0.1.0 LANGUAGES C CXX Fortran)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(LPVFE_WERROR "Treat warnings as errors" OFF)
option(LPVFE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LPVFE_BUILD_TESTS "Build the tests" ON)
option(LPVFE_BUILD_BENCHMARKS "Build the benchmarks" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(LPVFE_WERROR)
  add_compile_options(-Werror)
endif()
if(LPVFE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost REQUIRED)
find_package(Ceres REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(LAPACK REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_library(SLICOT_LIBRARY slicot REQUIRED)
find_library(CSDP_LIBRARY sdp REQUIRED)
find_path(CSDP_INCLUDE_DIR csdp/declarations.h REQUIRED)

# Generated version header: every file the tool writes carries it.
configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/lpvfe/version.h @ONLY)

# One static library per module folder under src/ (see docs/architecture.md).
# lpvfe_module(NAME DEPS ...) globs src/NAME/*.cpp so adding a file needs no CMake edit.
function(lpvfe_module name)
  cmake_parse_arguments(ARG "" "" "DEPS;INCLUDES" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${name}/*.cpp ${PROJECT_SOURCE_DIR}/src/${name}/*.f)
  if(sources)
    add_library(lpvfe_${name} STATIC ${sources})
    target_include_directories(lpvfe_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/generated
                                              PRIVATE ${PROJECT_SOURCE_DIR}/src ${ARG_INCLUDES})
    target_link_libraries(lpvfe_${name} PUBLIC ${ARG_DEPS})
  else()  # header-only so far
    add_library(lpvfe_${name} INTERFACE)
    target_include_directories(lpvfe_${name} INTERFACE ${PROJECT_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/generated)
    target_link_libraries(lpvfe_${name} INTERFACE ${ARG_DEPS})
  endif()
endfunction()

# BSD-clean modules (no GPL dependency): vehicle, estimation, sim, io, ident, report, codegen.
lpvfe_module(vehicle DEPS Eigen3::Eigen Boost::headers)
# GPL side: lti links Debian's SLICOT (GPL-2+), see docs/licensing.md.
lpvfe_module(lti DEPS Eigen3::Eigen ${SLICOT_LIBRARY} LAPACK::LAPACK gfortran)  # SLICOT is Fortran
lpvfe_module(lmi DEPS Eigen3::Eigen ${CSDP_LIBRARY} LAPACK::LAPACK INCLUDES ${CSDP_INCLUDE_DIR})
lpvfe_module(lpv DEPS lpvfe_lti lpvfe_lmi lpvfe_vehicle lpvfe_io)
lpvfe_module(estimation DEPS lpvfe_vehicle lpvfe_io Eigen3::Eigen)
lpvfe_module(io DEPS lpvfe_vehicle tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json PkgConfig::MATIO)
lpvfe_module(ident DEPS lpvfe_vehicle lpvfe_estimation lpvfe_io Ceres::ceres)
lpvfe_module(sim DEPS lpvfe_vehicle lpvfe_estimation lpvfe_io)
lpvfe_module(codegen DEPS lpvfe_io lpvfe_estimation lpvfe_vehicle)
lpvfe_module(report DEPS lpvfe_io)
# The identification's automatic differentiation (Ceres Jets carried through a recursion over every sample)
# runs about 100x slower unoptimised: the sanitizer build optimises that one module, so its tests (and the
# calibration inside the stress tests) stay within their time budget; the sanitizers still instrument it.
if(LPVFE_SANITIZE AND TARGET lpvfe_ident)
  target_compile_options(lpvfe_ident PRIVATE -O2)
endif()
# The stress campaign: calibrate, design (GPL side, through lpv), estimate.
lpvfe_module(stress DEPS lpvfe_lpv lpvfe_sim lpvfe_ident lpvfe_estimation lpvfe_io)

add_subdirectory(apps/lpvfe)
if(LPVFE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LPVFE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
