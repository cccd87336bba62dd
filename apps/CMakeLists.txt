# The command line: parsing (sift_main.cpp) and one file per command (commands/), which prints
# what its workflow returns and picks the exit code.
file(GLOB commands CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(sift sift_main.cpp ${commands})
target_include_directories(sift PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sift PRIVATE sift_coupling CLI11::CLI11 fmt::fmt)
if(MPI_CXX_FOUND)
  target_link_libraries(sift PRIVATE MPI::MPI_CXX)
  target_compile_definitions(sift PRIVATE SIFT_HAVE_MPI=1)
endif()
