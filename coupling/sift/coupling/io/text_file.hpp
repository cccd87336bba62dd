#pragma once
// Small text outputs (summaries, logs, XDMF indexes) written whole or not at all: into PATH.tmp,
// checked after the last byte and the close (a full disk fails there, not silently), then renamed
// over PATH, so a reader never sees half a file and an old one survives a failed write.
#include <string>

namespace sift::coupling {

// Throws IoError naming the path when it cannot be created (a bad or unwritable path: bad input),
// h5::WriteError when the writing fails (a full disk: a failed run).
void write_text_file(const std::string& path, const std::string& text);

}  // namespace sift::coupling
