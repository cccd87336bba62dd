# libFuzzer targets (`cmake --preset fuzz && cmake --build build-fuzz`), each run as
# `build-fuzz/fuzz/NAME fuzz/corpus/DIR -max_total_time=60`:
#   case_reader_fuzz          case files and a --set on their first line   fuzz/corpus (top level)
#   profile_file_fuzz         profile files (pde.initial.file, q_file, ...) fuzz/corpus/profile
#   set_override_fuzz         --set strings (case keys and interop.*)       fuzz/corpus/set
#   interop_lammps_fuzz       LAMMPS/LIGGGHTS dump custom + dump local      fuzz/corpus/lammps
#   interop_mercurydpm_fuzz   MercuryDPM .data + .fstat                     fuzz/corpus/mercurydpm
# Only the readers and what they need are instrumented.
set(sift_fuzz_case_sources
  ${CMAKE_SOURCE_DIR}/coupling/case/case_reader.cpp
  ${CMAKE_SOURCE_DIR}/coupling/case/case_schema.cpp
  ${CMAKE_SOURCE_DIR}/coupling/case/profile_file.cpp
  ${CMAKE_SOURCE_DIR}/common/error.cpp)
# The case checker asks the chute scene for its preconditions.
file(READ ${CMAKE_SOURCE_DIR}/coupling/case/case_reader.cpp sift_fuzz_reader_text)
if(sift_fuzz_reader_text MATCHES "chute_scene.hpp")
  list(APPEND sift_fuzz_case_sources ${CMAKE_SOURCE_DIR}/dem/scene/chute_scene.cpp)
endif()
set(sift_fuzz_interop_sources
  ${CMAKE_SOURCE_DIR}/coupling/interop/interop_config.cpp
  ${CMAKE_SOURCE_DIR}/coupling/interop/lammps_reader.cpp
  ${CMAKE_SOURCE_DIR}/coupling/interop/line_reader.cpp
  ${CMAKE_SOURCE_DIR}/coupling/interop/mercurydpm_reader.cpp
  ${CMAKE_SOURCE_DIR}/coupling/interop/raw_frame.cpp)

# The readers compiled once, instrumented, shared by the targets.
function(sift_fuzz_flags name)
  target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/common ${CMAKE_SOURCE_DIR}/cg
    ${CMAKE_SOURCE_DIR}/coupling ${CMAKE_SOURCE_DIR}/dem ${CMAKE_SOURCE_DIR}/continuum)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE tomlplusplus::tomlplusplus fmt::fmt Eigen3::Eigen)
endfunction()
add_library(sift_fuzz_case OBJECT ${sift_fuzz_case_sources})
sift_fuzz_flags(sift_fuzz_case)
add_library(sift_fuzz_interop OBJECT ${sift_fuzz_interop_sources})
sift_fuzz_flags(sift_fuzz_interop)

function(sift_add_fuzzer name main)
  add_executable(${name} ${main})
  foreach(lib ${ARGN})
    target_sources(${name} PRIVATE $<TARGET_OBJECTS:${lib}>)
  endforeach()
  sift_fuzz_flags(${name})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endfunction()

sift_add_fuzzer(case_reader_fuzz case_reader_fuzz.cpp sift_fuzz_case)
sift_add_fuzzer(profile_file_fuzz profile_file_fuzz.cpp sift_fuzz_case)
sift_add_fuzzer(set_override_fuzz set_override_fuzz.cpp sift_fuzz_case sift_fuzz_interop)
sift_add_fuzzer(interop_lammps_fuzz interop_dump_fuzz.cpp sift_fuzz_case sift_fuzz_interop)
sift_add_fuzzer(interop_mercurydpm_fuzz interop_dump_fuzz.cpp sift_fuzz_case sift_fuzz_interop)
target_compile_definitions(interop_mercurydpm_fuzz PRIVATE SIFT_FUZZ_MERCURYDPM)
