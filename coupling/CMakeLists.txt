# The application layer: case files, run files, interop, the pipeline, sweeps and cross-checks;
# the only layer that sees the engines (dem, LAMMPS), the coarse-graining (cg) and the PDE.
sift_add_library(sift_coupling ${CMAKE_CURRENT_SOURCE_DIR} sift_cg sift_dem sift_continuum sift_common
  GSL::gsl tomlplusplus::tomlplusplus Eigen3::Eigen MPI::MPI_C)
target_compile_definitions(sift_coupling PRIVATE SIFT_SCRIPTS_DIR="${CMAKE_SOURCE_DIR}/scripts")
