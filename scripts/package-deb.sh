#!/usr/bin/env bash
# The Debian package (docs/install.md): a Release build in build-deb/, then `cpack -G DEB`, which writes
# build-deb/lpvfe_<version>_<arch>.deb (the CLI in /usr/bin, the libraries, headers, CMake package and
# pkg-config file, the built-in data in /usr/share/lpvfe, the docs and licences in /usr/share/doc/lpvfe).
# Its Depends line: the shared libraries the executable links (dpkg-shlibdeps) and gnuplot for the figures.
# Install it with `sudo apt-get install ./build-deb/lpvfe_*.deb`. Not run by CI (a whole Release build).
# Arguments go to the cmake configure (e.g. -DLPVFE_MPI=OFF; -DLPVFE_WERROR=ON shares the ccache of a
# -Werror build).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
launcher=()
if command -v ccache > /dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B build-deb -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX=/usr -DLPVFE_BUILD_TESTS=OFF \
  -DLPVFE_BUILD_BENCHMARKS=OFF "${launcher[@]}" "$@" > build-deb.configure.log || { cat build-deb.configure.log; exit 1; }
cmake --build build-deb -j"$(nproc)"
(cd build-deb && cpack -G DEB)
ls -l build-deb/lpvfe_*.deb
dpkg-deb --field build-deb/lpvfe_*.deb Depends
