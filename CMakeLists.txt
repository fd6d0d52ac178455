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
# Campaigns over MPI ranks (docs/campaigns.md): on whenever CMake finds MPI; -DLPVFE_MPI=OFF builds without.
find_package(MPI COMPONENTS CXX QUIET)
option(LPVFE_MPI "Run campaigns over MPI ranks (mpirun -n N lpvfe campaign ...)" ${MPI_CXX_FOUND})
if(LPVFE_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "LPVFE_MPI=ON but CMake found no MPI (install libopenmpi-dev, or -DLPVFE_MPI=OFF)")
endif()

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# No binary or library embeds the source or build directory (assert's __FILE__, debug info; docs/install.md):
# both map to ".", the build directory last because it may lie inside the source tree.
add_compile_options(-ffile-prefix-map=${PROJECT_SOURCE_DIR}=. -ffile-prefix-map=${PROJECT_BINARY_DIR}=.)
# Static libraries that a shared object can link (the Python module of the bindings links them).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(LPVFE_WERROR)
  add_compile_options(-Werror)
endif()
if(LPVFE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  # Executables not position-independent here: UBSan's check data hold a pointer per check, each a dynamic
  # relocation in a PIE (.rela.dyn was a third of every -O0 test program: lpv_tests 165 -> 111 MB).
  # Shared objects (the Python module) stay position-independent.
  add_link_options($<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,EXECUTABLE>:-no-pie>)
endif()
# The libFuzzer harnesses of the readers (fuzz/, docs/fuzzing.md): clang only; every module they link is
# instrumented for coverage and the sanitizers. Build them alone: `cmake --build B --target lpvfe_fuzzers`.
option(LPVFE_FUZZ "Build the libFuzzer harnesses (needs clang)" OFF)
if(LPVFE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LPVFE_FUZZ=ON needs clang (CC=clang-14 CXX=clang++-14), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)  # CMAKE_INSTALL_INCLUDEDIR and the rest of the install layout (docs/install.md)
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost REQUIRED)
find_package(Ceres REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(LAPACK REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
find_package(ZLIB REQUIRED)  # io: a compressed MAT variable's header inflated and checked before matio parses it
find_library(SLICOT_LIBRARY slicot REQUIRED)
find_library(CSDP_LIBRARY sdp REQUIRED)
find_path(CSDP_INCLUDE_DIR csdp/declarations.h REQUIRED)
# Python bindings (python/, docs/python.md): the module `lpvfe` on pybind11 and numpy from Debian, built
# whenever CMake finds pybind11 (pybind11-dev). Its extension links the static module libraries into a
# shared object: they are position-independent (CMAKE_POSITION_INDEPENDENT_CODE above).
find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
find_package(pybind11 CONFIG QUIET)
option(LPVFE_PYTHON "Build the Python module lpvfe (pybind11, numpy)" ${pybind11_FOUND})
if(LPVFE_PYTHON)
  if(NOT pybind11_FOUND OR NOT Python3_FOUND)
    message(FATAL_ERROR "LPVFE_PYTHON=ON needs pybind11 and Python 3 (install pybind11-dev python3-dev), or -DLPVFE_PYTHON=OFF")
  endif()
endif()

# Generated version header: every file the tool writes carries it.
configure_file(cmake/version.h.in ${CMAKE_BINARY_DIR}/generated/lpvfe/version.h @ONLY)

# One static library per module folder under src/ (see docs/architecture.md).
# lpvfe_module(NAME DEPS ...) globs src/NAME/*.cpp so adding a file needs no CMake edit; FOLDER names another
# folder under src/ (the workflow layer's design part, src/workflow/design, is the module workflow_design).
function(lpvfe_module name)
  cmake_parse_arguments(ARG "" "FOLDER" "DEPS;INCLUDES" ${ARGN})
  if(NOT ARG_FOLDER)
    set(ARG_FOLDER ${name})
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/${ARG_FOLDER}/*.cpp ${PROJECT_SOURCE_DIR}/src/${ARG_FOLDER}/*.c
                    ${PROJECT_SOURCE_DIR}/src/${ARG_FOLDER}/*.f)
  if(sources)
    add_library(lpvfe_${name} STATIC ${sources})
    target_include_directories(lpvfe_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                     $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>
                                                     $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                              PRIVATE ${PROJECT_SOURCE_DIR}/src ${ARG_INCLUDES})
    target_link_libraries(lpvfe_${name} PUBLIC ${ARG_DEPS})
  else()  # header-only so far
    add_library(lpvfe_${name} INTERFACE)
    target_include_directories(lpvfe_${name} INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                        $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>
                                                        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
    target_link_libraries(lpvfe_${name} INTERFACE ${ARG_DEPS})
  endif()
  set_target_properties(lpvfe_${name} PROPERTIES EXPORT_NAME ${name})  # lpvfe::<module> in the installed package
endfunction()

# BSD-clean modules (no GPL dependency): LPVFE_BSD_MODULES below, checked by tests/licensing.
lpvfe_module(vehicle DEPS Eigen3::Eigen Boost::headers)
# The run-time estimator's C99 kernel (docs/architecture.md, "The kernel"): estimation wraps it, codegen copies
# it. Its lpvfe_config.h (double, libm, the library's array bounds) sits beside it; codegen writes another.
lpvfe_module(kernel)
target_include_directories(lpvfe_kernel PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src/kernel>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/lpvfe/kernel>)
set_target_properties(lpvfe_kernel PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_link_libraries(lpvfe_kernel PUBLIC m)
# The kernel's two files as byte arrays for codegen, so that the lpvfe binary stands alone and emits exactly
# the bytes the library compiled (re-generated when either file changes).
set(kernel_embed "// Generated by CMakeLists.txt from src/kernel: do not edit.\n#pragma once\n")
foreach(kernel_file lpvfe_kernel.h lpvfe_kernel.c)
  set(kernel_path ${PROJECT_SOURCE_DIR}/src/kernel/${kernel_file})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${kernel_path})
  file(READ ${kernel_path} kernel_hex HEX)
  string(LENGTH "${kernel_hex}" kernel_hex_length)
  math(EXPR kernel_bytes "${kernel_hex_length} / 2")
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," kernel_array "${kernel_hex}")
  string(MAKE_C_IDENTIFIER ${kernel_file} kernel_id)
  string(APPEND kernel_embed "inline constexpr unsigned char k_${kernel_id}[${kernel_bytes}] = {${kernel_array}};\n")
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_BINARY_DIR}/generated/lpvfe/kernel_source.h CONTENT "${kernel_embed}" @ONLY)
# GPL side: lti links Debian's SLICOT (GPL-2+), see docs/licensing.md.
lpvfe_module(lti DEPS Eigen3::Eigen ${SLICOT_LIBRARY} LAPACK::LAPACK gfortran)  # SLICOT is Fortran
lpvfe_module(lmi DEPS Eigen3::Eigen ${CSDP_LIBRARY} LAPACK::LAPACK INCLUDES ${CSDP_INCLUDE_DIR})
lpvfe_module(lpv DEPS lpvfe_lti lpvfe_lmi lpvfe_vehicle lpvfe_io)
lpvfe_module(estimation DEPS lpvfe_kernel lpvfe_vehicle lpvfe_io Eigen3::Eigen)
lpvfe_module(io DEPS lpvfe_vehicle tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json PkgConfig::MATIO ZLIB::ZLIB)
lpvfe_module(ident DEPS lpvfe_vehicle lpvfe_estimation lpvfe_io lpvfe_sim Ceres::ceres)  # sim: the log's unit check
lpvfe_module(sim DEPS lpvfe_vehicle lpvfe_estimation lpvfe_io)
lpvfe_module(codegen DEPS lpvfe_io lpvfe_estimation lpvfe_vehicle)
lpvfe_module(report DEPS lpvfe_io)
# Semi-active suspension control with the estimate (docs/control.md): ride metrics, laws, duty mapping, the
# closed loop of plant, sensors, estimator and controller.
lpvfe_module(control DEPS lpvfe_sim lpvfe_estimation lpvfe_vehicle lpvfe_io)
# The workflow layer under the CLI (and the Python bindings): the run-time part (estimate a log, run a
# scenario, identify and calibrate a damper, mimic a fault) is BSD; the design part (design, analyze, the
# default design, reproduce) links the synthesis side.
lpvfe_module(workflow DEPS lpvfe_sim lpvfe_ident lpvfe_estimation lpvfe_io lpvfe_vehicle lpvfe_control)
lpvfe_module(workflow_design FOLDER workflow/design DEPS lpvfe_workflow lpvfe_stress lpvfe_lpv lpvfe_report lpvfe_io
                tomlplusplus::tomlplusplus)
# The identification's automatic differentiation (Ceres Jets carried through a recursion over every sample)
# runs about 100x slower unoptimised: the sanitizer build optimises that one module, so its tests (and the
# calibration inside the stress tests) stay within their time budget; the sanitizers still instrument it.
if(LPVFE_SANITIZE AND TARGET lpvfe_ident)
  target_compile_options(lpvfe_ident PRIVATE -O2)
endif()
# The stress campaign: calibrate, design (GPL side, through lpv), estimate.
lpvfe_module(stress DEPS lpvfe_lpv lpvfe_sim lpvfe_ident lpvfe_estimation lpvfe_io)
# Campaigns: many stress-runner cases from factors, on threads or MPI ranks (docs/campaigns.md).
lpvfe_module(campaign DEPS lpvfe_stress lpvfe_io Threads::Threads)
if(LPVFE_MPI)
  target_link_libraries(lpvfe_campaign PRIVATE MPI::MPI_CXX)
  target_compile_definitions(lpvfe_campaign PRIVATE LPVFE_HAVE_MPI=1)
endif()

# The licensing boundary (docs/licensing.md): every BSD module's transitive link libraries, written at
# configure time for tests/licensing, which fails if one reaches the GPL side (SLICOT, through lpvfe_lti) or
# CSDP, or if a BSD module's source includes one of their headers.
set(LPVFE_BSD_MODULES kernel vehicle estimation io ident sim codegen report control workflow)
function(lpvfe_collect_links item out_var)
  set(seen ${${out_var}})
  string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" item "${item}")
  if(item IN_LIST seen OR item MATCHES "^\\$<")
    return()
  endif()
  list(APPEND seen "${item}")
  if(TARGET ${item})
    get_target_property(type ${item} TYPE)
    set(links "")
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(direct ${item} LINK_LIBRARIES)
      if(direct)
        list(APPEND links ${direct})
      endif()
    endif()
    get_target_property(interface ${item} INTERFACE_LINK_LIBRARIES)
    if(interface)
      list(APPEND links ${interface})
    endif()
    foreach(link IN LISTS links)
      lpvfe_collect_links("${link}" seen)
    endforeach()
  endif()
  set(${out_var} ${seen} PARENT_SCOPE)
endfunction()
set(licensing_text "")
foreach(module IN LISTS LPVFE_BSD_MODULES)
  set(links "")
  lpvfe_collect_links(lpvfe_${module} links)
  list(REMOVE_ITEM links lpvfe_${module})
  string(APPEND licensing_text "${module}: ${links}\n")
endforeach()
file(WRITE ${CMAKE_BINARY_DIR}/generated/licensing_links.txt "${licensing_text}")

add_subdirectory(apps/lpvfe)
if(LPVFE_FUZZ)
  add_subdirectory(fuzz)
endif()
if(LPVFE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(LPVFE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(LPVFE_PYTHON)
  add_subdirectory(python)
endif()

# ---- Install, exported package, relocatable data, Debian package (issue 14; docs/install.md) ----------------
# The shipped data where the executable finds it (io/data_directory.h): <build>/share/lpvfe links to the
# source folders, as <prefix>/share/lpvfe holds their copies; the lpvfe binary never reads the source path.
# Then the install rules, the lpvfe::runtime / lpvfe::synthesis package, lpvfe-runtime.pc and CPack.
include(cmake/lpvfe_install.cmake)
