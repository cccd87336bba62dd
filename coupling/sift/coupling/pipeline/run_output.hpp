#pragma once
// What `sift run` writes besides /cg and /pde: /dem attributes, /fit, /compare (DESIGN §8),
// the summary table and the report folder (summary.md and the plots).
#include <string>

#include "sift/coupling/case/case.hpp"
#include "sift/coupling/pipeline/analysis.hpp"
#include "sift/coupling/pipeline/dem_record.hpp"
#include "sift/h5/h5.hpp"

namespace sift::coupling {

void write_dem_attributes(const h5::Group& root, const Case& c, const DemRecord& dem);
void write_fit_group(const h5::Group& root, const Case& c, const Analysis& a);
void write_compare_group(const h5::Group& root, const Case& c, const Analysis& a);

std::string report_dir_for(const std::string& run_file);  // OUT.h5 -> OUT_report
std::string summary_markdown(const Case& c, const Analysis& a, const DemRecord& dem,
                             const std::string& run_file);
// Writes summary.md and, with `plots`, runs scripts/plot_report.py (Debian python3 with
// matplotlib and h5py) for the PNG plots; without them, says how to get the plots and carries on.
void write_report(const std::string& dir, const std::string& summary, const std::string& run_file,
                  bool quiet, bool plots = true);

}  // namespace sift::coupling
