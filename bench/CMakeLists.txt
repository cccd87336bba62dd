# One program per benchmark: bench/NAME.cpp -> NAME. They print `NAME key=value ...` lines and
# update their table in docs/performance.md; they are never run by the tests.
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# dem_vs_lammps runs LAMMPS beside sift: built only where CMake finds Debian's lmp.
find_program(SIFT_BENCH_LMP NAMES lmp lmp_serial lmp_stable)
foreach(src ${benches})
  get_filename_component(name ${src} NAME_WE)
  if(name STREQUAL "dem_vs_lammps" AND NOT SIFT_BENCH_LMP)
    continue()
  endif()
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sift_coupling fmt::fmt)
  target_compile_definitions(${name} PRIVATE SIFT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
