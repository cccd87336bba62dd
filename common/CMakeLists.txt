sift_add_library(sift_common ${CMAKE_CURRENT_SOURCE_DIR} fmt::fmt hdf5::hdf5)
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/sift/version.hpp @ONLY)
target_include_directories(sift_common PUBLIC ${CMAKE_CURRENT_BINARY_DIR}/generated)
# The commit, stamped at every build (cmake/git_commit.cmake), into one small source file.
set(commit_source ${CMAKE_CURRENT_BINARY_DIR}/generated/git_commit.cpp)
add_custom_target(sift_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${commit_source}
          -P ${CMAKE_SOURCE_DIR}/cmake/git_commit.cmake
  BYPRODUCTS ${commit_source}
  COMMENT "" VERBATIM)
target_sources(sift_common PRIVATE ${commit_source})
add_dependencies(sift_common sift_git_commit)
