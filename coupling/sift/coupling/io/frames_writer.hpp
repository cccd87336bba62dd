#pragma once
// Particle snapshots in the run file (DESIGN §8): /dem/frames/NNNNNN/{position, velocity, omega,
// radius, mass, species} with attribute time, optionally contacts/{i, j, force, contact_point},
// and an XDMF file beside the HDF5 file so that ParaView opens the frames as a time series of
// point clouds with species, radius and velocity. Reading a frame back gives the Frame the
// coarse-graining takes, so `sift cg` sees exactly what the run saw.
#include <string>
#include <vector>

#include "sift/cg/frame.hpp"
#include "sift/h5/h5.hpp"

namespace sift::coupling {

std::string frame_name(long index);  // "000042"

// omega may be empty (written as zeros). Lengths, velocities and times are scaled by `length`
// and `time` (1 for a scaled case) on the way out and back in.
void write_frame(const h5::Group& root, long index, const cg::Frame& f,
                 const std::vector<Eigen::Vector3d>& omega, bool with_contacts,
                 double length = 1.0, double time = 1.0, double mass = 1.0);

cg::Frame read_frame(const h5::Group& root, const std::string& name, double length = 1.0,
                 double time = 1.0, double mass = 1.0);
std::vector<std::string> frame_names(const h5::Group& root);  // sorted

// XDMF for the frames present in the HDF5 file at h5_path; written to xdmf_path.
void write_xdmf(const std::string& xdmf_path, const std::string& h5_path);

}  // namespace sift::coupling
