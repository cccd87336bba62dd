#pragma once
// What the run file's /dem attributes and the summary say about the DEM that ran, whichever
// engine it was (sift's own or LAMMPS).
#include <Eigen/Core>
#include <string>

namespace sift::coupling {

struct DemRecord {
  std::string engine = "sift";  // the case's dem.engine
  std::string engine_version;   // sift's version and commit, or LAMMPS's version line
  int n_flow = 0, n_base = 0;
  long long steps = 0;          // time steps done
  long long first_step = 0;     // the first step counted in the rate: 0 when the wall time of
                                // every segment is known (sift's engine), else where this
                                // process resumed (LAMMPS)
  double dt = 0.0;              // scaled time
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  // scaled units
  int workers = 1;              // OpenMP threads (sift) or MPI ranks (LAMMPS)
  long long rebuilds = -1;      // neighbour-list builds (sift's engine; -1: not counted)
};

}  // namespace sift::coupling
