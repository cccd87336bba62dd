#pragma once
// Putting a finished file under its final name so that a crash or power loss leaves either the
// old state or the complete new file there, never an empty or truncated one: the file's data is
// synced to disk before the rename, and the folder after it (the rename itself is then durable).
// Used for the checkpoints, the run file's commit (.partial -> .h5) and the text files.
#include <string>

namespace sift::coupling {

// fsync(from), rename(from, to), fsync(to's folder). Failures are h5::WriteError (a failed run,
// exit 3: the disk, not the input), `what` naming the file in the message ("the checkpoint").
void durable_rename(const std::string& from, const std::string& to, const std::string& what);

}  // namespace sift::coupling
