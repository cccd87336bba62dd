# libFuzzer target for the case reader: `cmake --preset fuzz && cmake --build build-fuzz
# --target case_reader_fuzz && build-fuzz/fuzz/case_reader_fuzz fuzz/corpus -max_total_time=60`.
# Only the case reader and what it needs are instrumented.
add_executable(case_reader_fuzz case_reader_fuzz.cpp
  ${CMAKE_SOURCE_DIR}/coupling/case/case_reader.cpp
  ${CMAKE_SOURCE_DIR}/coupling/case/case_schema.cpp
  ${CMAKE_SOURCE_DIR}/common/error.cpp)
target_include_directories(case_reader_fuzz PRIVATE ${CMAKE_SOURCE_DIR}/common
  ${CMAKE_SOURCE_DIR}/coupling ${CMAKE_SOURCE_DIR}/dem ${CMAKE_SOURCE_DIR}/continuum)
target_compile_options(case_reader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(case_reader_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_libraries(case_reader_fuzz PRIVATE tomlplusplus::tomlplusplus fmt::fmt)
