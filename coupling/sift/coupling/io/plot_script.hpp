#pragma once
// Runs one of sift's plotting scripts (scripts/NAME.py) with Debian's /usr/bin/python3, headless.
// Plots are an extra: without python3-matplotlib/h5py the caller's job still succeeds, and the
// user is told how to get them.
#include <string>
#include <vector>

namespace sift::coupling {

// The script gets `args`, with `out_dir` (one of them) replaced by a staging folder inside it; its
// files replace the folder's plots only when it succeeded, and plots a previous call left there
// that this one did not make are removed (the folder's .sift-plots lists them). Returns true when
// the script ran and succeeded; otherwise says why on stderr (unless quiet): its last line, a
// full disk or a missing module.
bool run_plot_script(const std::string& script, const std::vector<std::string>& args,
                     const std::string& out_dir, bool quiet);
// The same for a script at any path (tests; sift's own scripts are found by name above).
bool run_plot_script_at(const std::string& script_path, const std::vector<std::string>& args,
                        const std::string& out_dir, bool quiet);
// Removes the plots an earlier call left in out_dir (those its .sift-plots lists) and the list:
// for a folder whose report is new but gets no plots of its own (the script failed or was not
// run), so that the new summary never sits beside the last run's figures.
void remove_plots(const std::string& out_dir);

}  // namespace sift::coupling
