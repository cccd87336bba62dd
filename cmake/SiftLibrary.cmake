# sift_add_library(NAME DIR DEPS...): one library per layer, sources found by glob so that a new
# file needs no CMake edit; the layer's public headers live in DIR/sift/<layer>/.
function(sift_add_library name dir)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(sources)
    add_library(${name} STATIC ${sources})
    target_include_directories(${name} PUBLIC ${dir})
    target_link_libraries(${name} PUBLIC ${ARGN})
  else()  # headers only, so far
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${dir})
    target_link_libraries(${name} INTERFACE ${ARGN})
  endif()
endfunction()

# sift_add_test_suite(NAME DIR LIBS...): every *_test.cpp in DIR becomes part of test program NAME
# and each TEST_CASE a CTest test; *_slow_test.cpp go to NAME_slow with CTest label "slow".
function(sift_add_test_suite name dir)
  file(GLOB fast CONFIGURE_DEPENDS ${dir}/*_test.cpp)
  file(GLOB slow CONFIGURE_DEPENDS ${dir}/*_slow_test.cpp)
  if(slow)
    list(REMOVE_ITEM fast ${slow})
  endif()
  file(GLOB support CONFIGURE_DEPENDS ${dir}/support/*.cpp)
  foreach(kind fast slow)
    if(NOT ${kind})
      continue()
    endif()
    set(target ${name})
    set(label ${name})
    if(kind STREQUAL "slow")
      set(target ${name}_slow)
      set(label "slow")
    endif()
    add_executable(${target} ${${kind}} ${support})
    target_link_libraries(${target} PRIVATE Catch2::Catch2WithMain ${ARGN})
    target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
    target_compile_definitions(${target} PRIVATE
      SIFT_SOURCE_DIR="${CMAKE_SOURCE_DIR}" SIFT_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared")
    # --warn NoTests: a name CTest cannot pass whole (a ";" splits it) matches no test case and
    # must fail, not pass with nothing run.
    catch_discover_tests(${target} EXTRA_ARGS --warn NoTests PROPERTIES LABELS ${label}
      WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  endforeach()
endfunction()
