#include <catch2/catch.hpp>

#include <cvode/cvode.h>

#include <vector>

#include "sift/continuum/integrators/sundials_handles.hpp"
#include "sift/error.hpp"

using namespace sift::continuum::sundials;

TEST_CASE("check turns a SUNDIALS flag into SolverError with the flag's name", "[continuum][sundials]") {
  CHECK(check(0, "CVode", 1.0, Package::cvode) == 0);
  CHECK(check(CV_TSTOP_RETURN, "CVode", 1.0, Package::cvode) == CV_TSTOP_RETURN);
  try {
    check(CV_TOO_MUCH_WORK, "CVode", 0.25, Package::cvode);
    FAIL("no exception");
  } catch (const sift::SolverError& e) {
    CHECK(e.name() == "CVode");
    CHECK(e.t() == 0.25);
    CHECK(e.flag() == CV_TOO_MUCH_WORK);
    CHECK(std::string(e.what()).find("CV_TOO_MUCH_WORK") != std::string::npos);
  }
  CHECK_THROWS_AS(check(-2, "ERKStepEvolve", 0.0, Package::erkstep), sift::SolverError);
}

TEST_CASE("Owners are move-only and release their handle once", "[continuum][sundials]") {
  Context ctx = make_context();
  const std::vector<double> values{1.0, 2.0, 3.0};
  Vector v = make_vector(values, ctx.get());
  CHECK(data(v.get())[2] == 3.0);
  Vector w = std::move(v);
  CHECK(v.get() == nullptr);
  CHECK(w.get() != nullptr);
  // The fast operations give the serial results.
  N_Vector x = w.get();
  Vector y(N_VClone(x));
  N_VScale(2.0, x, y.get());
  CHECK(data(y.get())[1] == 4.0);
  CHECK(N_VWrmsNorm(x, y.get()) == Approx(std::sqrt((4.0 + 64.0 + 324.0) / 3.0)));
  N_VLinearSum(1.0, x, -0.5, y.get(), y.get());
  CHECK(N_VMaxNorm(y.get()) == 0.0);
  w = Vector();
  CHECK(w.get() == nullptr);
}
