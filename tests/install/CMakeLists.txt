# The install test (tests/install/install_test.sh, docs/install.md): installs this build into a temporary
# prefix, moves it, runs the installed lpvfe and builds examples/consumer against it.
get_target_property(lpvfe_cxx_launcher lpvfe CXX_COMPILER_LAUNCHER)
if(NOT lpvfe_cxx_launcher)
  set(lpvfe_cxx_launcher "${CMAKE_CXX_COMPILER_LAUNCHER}")
endif()
add_test(NAME install_relocated_prefix
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                 $<IF:$<BOOL:${LPVFE_SANITIZE}>,ON,OFF> ${CMAKE_CXX_COMPILER} "${lpvfe_cxx_launcher}")
# The consumer's compile is most of it (11-15 s in Release with ccache; longer under the sanitizers).
set_tests_properties(install_relocated_prefix PROPERTIES TIMEOUT 300)
