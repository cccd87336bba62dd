# The 1D segregation PDE. Depends on sift_common only: never on dem/ or coupling/.
sift_add_library(sift_continuum ${CMAKE_CURRENT_SOURCE_DIR} sift_common
  SUNDIALS::cvode SUNDIALS::arkode SUNDIALS::nvecserial
  SUNDIALS::sunmatrixband SUNDIALS::sunlinsolband SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
