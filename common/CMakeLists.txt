sift_add_library(sift_common ${CMAKE_CURRENT_SOURCE_DIR} fmt::fmt hdf5::hdf5)
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/sift/version.hpp @ONLY)
target_include_directories(sift_common PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
