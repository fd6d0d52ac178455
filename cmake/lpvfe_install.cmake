# Install rules, the exported CMake package, the pkg-config file and the CPack .deb (docs/install.md).
# Included at the end of the top-level CMakeLists.txt, after every target exists.

# The built-in data (vehicles, designs, scenarios, campaigns): linked into <build>/share/lpvfe, so that the
# build tree's binary (<build>/lpvfe) finds it by the rule an installed one uses (<exe dir>/share/lpvfe or
# <exe dir>/../share/lpvfe), and copied to <prefix>/share/lpvfe by the install.
set(LPVFE_DATA_FOLDERS vehicles designs scenarios campaigns)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/lpvfe)
foreach(folder IN LISTS LPVFE_DATA_FOLDERS)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${CMAKE_BINARY_DIR}/share/lpvfe/${folder} SYMBOLIC)
endforeach()

# The licensing boundary as two targets (docs/licensing.md): lpvfe::runtime is the BSD modules
# (LPVFE_BSD_MODULES) and pulls in neither SLICOT nor CSDP; lpvfe::synthesis adds the GPL side.
set(LPVFE_SYNTHESIS_MODULES lti lmi lpv stress workflow_design campaign)
add_library(lpvfe_runtime INTERFACE)
foreach(module IN LISTS LPVFE_BSD_MODULES)
  target_link_libraries(lpvfe_runtime INTERFACE lpvfe_${module})
endforeach()
add_library(lpvfe_synthesis INTERFACE)
target_link_libraries(lpvfe_synthesis INTERFACE lpvfe_runtime)
foreach(module IN LISTS LPVFE_SYNTHESIS_MODULES)
  target_link_libraries(lpvfe_synthesis INTERFACE lpvfe_${module})
endforeach()
set_target_properties(lpvfe_runtime PROPERTIES EXPORT_NAME runtime)
set_target_properties(lpvfe_synthesis PROPERTIES EXPORT_NAME synthesis)
add_library(lpvfe::runtime ALIAS lpvfe_runtime)
add_library(lpvfe::synthesis ALIAS lpvfe_synthesis)

set(LPVFE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/lpvfe)
set(LPVFE_DATA_DESTINATION ${CMAKE_INSTALL_DATADIR}/lpvfe)
install(TARGETS lpvfe RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set(lpvfe_library_targets lpvfe_runtime lpvfe_synthesis)
foreach(module IN LISTS LPVFE_BSD_MODULES LPVFE_SYNTHESIS_MODULES)
  list(APPEND lpvfe_library_targets lpvfe_${module})
endforeach()
install(TARGETS ${lpvfe_library_targets} EXPORT lpvfeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/lpvfe DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_BINARY_DIR}/generated/lpvfe/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lpvfe)
# The kernel's C headers: estimation's public headers include lpvfe_kernel.h, which includes lpvfe_config.h.
install(FILES ${PROJECT_SOURCE_DIR}/src/kernel/lpvfe_kernel.h ${PROJECT_SOURCE_DIR}/src/kernel/lpvfe_config.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lpvfe/kernel)
foreach(folder IN LISTS LPVFE_DATA_FOLDERS)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder} DESTINATION ${LPVFE_DATA_DESTINATION})
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${PROJECT_SOURCE_DIR}/README.md ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/COPYING.md
        DESTINATION ${CMAKE_INSTALL_DOCDIR})

# find_package(lpvfe CONFIG): lpvfeConfig.cmake finds what the exported targets link, then lpvfeTargets.cmake.
include(CMakePackageConfigHelpers)
install(EXPORT lpvfeTargets NAMESPACE lpvfe:: DESTINATION ${LPVFE_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/lpvfeConfig.cmake.in ${CMAKE_BINARY_DIR}/generated/lpvfeConfig.cmake
                              INSTALL_DESTINATION ${LPVFE_CMAKE_DIR} PATH_VARS CMAKE_INSTALL_INCLUDEDIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/generated/lpvfeConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/generated/lpvfeConfig.cmake ${CMAKE_BINARY_DIR}/generated/lpvfeConfigVersion.cmake
        DESTINATION ${LPVFE_CMAKE_DIR})

# pkg-config for the run-time part: the BSD libraries in link order and what they link.
# Relocatable: the prefix is found from the .pc file's own directory (lib/pkgconfig or lib/<triplet>/pkgconfig).
file(RELATIVE_PATH LPVFE_PC_PREFIX_FROM_PCFILEDIR /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(${PROJECT_SOURCE_DIR}/cmake/lpvfe-runtime.pc.in ${CMAKE_BINARY_DIR}/generated/lpvfe-runtime.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/generated/lpvfe-runtime.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

# The Debian package: `bash scripts/package-deb.sh` (a Release build in build-deb/, then cpack -G DEB).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME lpvfe)
set(CPACK_PACKAGE_VENDOR "the lpvfe authors")
set(CPACK_PACKAGE_CONTACT "the lpvfe authors <lpvfe@invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Fault estimation for electro-rheological dampers with an LPV observer")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # lpvfe_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_LICENSE "GPL-2+ (the lpvfe executable and synthesis libraries: SLICOT); BSD-3-Clause sources")
# The shared libraries the executable links (dpkg-shlibdeps), plus the programs it runs: gnuplot for the
# figures of report and reproduce.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS "gnuplot-nox | gnuplot")
# The headers and static libraries need the dependencies' development packages to be used (docs/install.md).
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libeigen3-dev, libboost-dev, libceres-dev, libtomlplusplus-dev, nlohmann-json3-dev, libmatio-dev, libslicot-dev, libsdp-dev, liblapack-dev")
include(CPack)
