sift_add_test_suite(test_common ${CMAKE_CURRENT_SOURCE_DIR}/common sift_common)
sift_add_test_suite(test_dem ${CMAKE_CURRENT_SOURCE_DIR}/dem sift_dem)
sift_add_test_suite(test_continuum ${CMAKE_CURRENT_SOURCE_DIR}/continuum sift_continuum Eigen3::Eigen)
sift_add_test_suite(test_cg ${CMAKE_CURRENT_SOURCE_DIR}/cg sift_cg)
sift_add_test_suite(test_coupling ${CMAKE_CURRENT_SOURCE_DIR}/coupling sift_coupling)
sift_add_test_suite(test_cli ${CMAKE_CURRENT_SOURCE_DIR}/cli sift_coupling)
foreach(t test_cli test_cli_slow)
  if(TARGET ${t})
    add_dependencies(${t} sift)
    target_compile_definitions(${t} PRIVATE SIFT_EXE="$<TARGET_FILE:sift>"
                                            SIFT_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
endforeach()
# The real-LAMMPS interop test (tests/cli/interop_lammps_slow_test.cpp) is compiled only where
# LAMMPS is installed (scripts/install-deps --with-lammps: Debian's package, binary lmp); CI's
# .ci/run fails when it did not run.
find_program(SIFT_LMP_EXE NAMES lmp lmp_serial lmp_stable)
if(SIFT_LMP_EXE AND TARGET test_cli_slow)
  target_compile_definitions(test_cli_slow PRIVATE SIFT_LMP_EXE="${SIFT_LMP_EXE}")
endif()
