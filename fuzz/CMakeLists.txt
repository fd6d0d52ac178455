# libFuzzer harnesses, one per reader (docs/fuzzing.md). Each links the module that owns its reader; the
# campaign file's reader is compiled in directly, because its module (campaign) also runs designs and would
# pull the whole synthesis side into a build that only needs the parser.
set(lpvfe_fuzzers scenario vehicle design_config gains csv mat campaign stress_campaign)
foreach(name IN LISTS lpvfe_fuzzers)
  add_executable(${name}_fuzzer ${name}_fuzzer.cpp)
  target_link_libraries(${name}_fuzzer PRIVATE lpvfe_io)
  target_include_directories(${name}_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_definitions(${name}_fuzzer PRIVATE LPVFE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(gains_fuzzer PRIVATE lpvfe_estimation)
target_sources(campaign_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/src/campaign/campaign_file.cpp
                                       ${PROJECT_SOURCE_DIR}/src/campaign/sampling.cpp)
target_link_libraries(campaign_fuzzer PRIVATE lpvfe_estimation)
list(TRANSFORM lpvfe_fuzzers APPEND _fuzzer OUTPUT_VARIABLE lpvfe_fuzzer_targets)
add_custom_target(lpvfe_fuzzers DEPENDS ${lpvfe_fuzzer_targets})
