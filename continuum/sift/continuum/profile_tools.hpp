#pragma once
// Evaluation of a Profile (piecewise linear through its points, constant beyond its ends):
// pointwise, and exactly averaged over each cell of a grid (the integral of a piecewise linear
// function is a sum of trapezoids, so no quadrature error enters the initial data).
#include <string_view>
#include <vector>

#include "sift/continuum/grid.hpp"
#include "sift/continuum/pde_params.hpp"

namespace sift::continuum {

// Throws std::invalid_argument naming `what` unless z and value have equal size >= 1 and z is
// non-decreasing (a repeated z gives a jump).
void validate_profile(const Profile& p, std::string_view what);

double evaluate(const Profile& p, double z);

// Exact average of the interpolant over [a, b] (a < b).
double average(const Profile& p, double a, double b);

// The interpolant's largest value on [a, b] (a <= b): at an end, or at a point inside.
double max_on(const Profile& p, double a, double b);

std::vector<double> cell_averages(const Profile& p, const Grid& grid);

}  // namespace sift::continuum
