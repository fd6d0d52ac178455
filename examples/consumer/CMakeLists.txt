# An example program built on an installed lpvfe (docs/install.md): the run-time estimator on a CSV log.
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<lpvfe prefix>
#   cmake --build build-consumer && build-consumer/lpvfe_consumer GAINS LOG.csv OUT.csv
cmake_minimum_required(VERSION 3.22)
project(lpvfe_consumer LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(lpvfe CONFIG REQUIRED)
add_executable(lpvfe_consumer main.cpp)
# lpvfe::runtime is the BSD part: the estimator, the file readers, the workflows; no SLICOT, no CSDP.
target_link_libraries(lpvfe_consumer PRIVATE lpvfe::runtime)
