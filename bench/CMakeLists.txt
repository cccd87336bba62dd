# One program per benchmark: bench/NAME.cpp -> NAME. They print `NAME key=value ...` lines and
# update their table in docs/performance.md; they are never run by the tests.
file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${benches})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE sift_coupling fmt::fmt)
  target_compile_definitions(${name} PRIVATE SIFT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endforeach()
