#pragma once
// Finding and running LAMMPS's `lmp`: alone for one rank, under an MPI launcher for more.
//   lmp:      $SIFT_LMP if set, else `lmp` on PATH (Debian's lammps package:
//             scripts/install-deps --with-lammps).
//   launcher: $SIFT_LAMMPS_LAUNCHER if set (e.g. "srun" inside a Slurm allocation; the words
//             are followed by "-n R"), else "srun" when $SLURM_JOB_ID is set, else "mpirun".
#include <atomic>
#include <optional>
#include <string>
#include <vector>

namespace sift::coupling::lammps {

// An executable by name (a name with a '/' as given), or nullopt.
std::optional<std::string> find_on_path(const std::string& name);

// The lmp executable, or nullopt when there is none.
std::optional<std::string> find_lmp();

// The argument vector that runs `lmp -in deck -log log` on `ranks` ranks.
std::vector<std::string> lmp_command(const std::string& lmp, int ranks, const std::string& deck,
                                     const std::string& log);

// LAMMPS's version line ("LAMMPS (29 Sep 2021 - Update 2)") from a log it wrote; "" if none.
std::string version_from_log(const std::string& log);

// The first "ERROR..." line of a LAMMPS log (with the next line, which names the command), or
// its last lines when it has none.
std::string error_from_log(const std::string& log);

// Why a launcher refused to start LAMMPS at all, from its output (`output` of run_process),
// in words that say what to do: OpenMPI's mpirun refusing to run as root. "" if it is not that.
std::string launcher_refusal(const std::string& output);

// Runs argv (argv[0] looked up on PATH) in `dir`, stdout and stderr to `output`; returns the
// exit status (128 + signal when killed). When *stop becomes non-zero the child is sent
// SIGTERM. Throws std::runtime_error when it cannot start.
int run_process(const std::vector<std::string>& argv, const std::string& dir,
                const std::string& output, const std::atomic<int>* stop = nullptr);

}  // namespace sift::coupling::lammps
