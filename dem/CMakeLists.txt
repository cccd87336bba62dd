# The particle engine. Depends on sift_common only: never on continuum/ or coupling/.
sift_add_library(sift_dem ${CMAKE_CURRENT_SOURCE_DIR} sift_common Eigen3::Eigen OpenMP::OpenMP_CXX)
