# The coarse-graining (Weinhart, Luding & Thornton 2013, mixture form) and the fits of B, B_kin,
# c and q: the science of the coupling, on frames of particles and contacts from any engine.
# Depends on sift_common and Eigen only: never on dem/, continuum/ or the application layer.
sift_add_library(sift_cg ${CMAKE_CURRENT_SOURCE_DIR} sift_common Eigen3::Eigen OpenMP::OpenMP_CXX)
