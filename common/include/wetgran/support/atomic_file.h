// Writing a file so that a reader never sees it half-written: the text goes to a temporary file next to
// the target (same directory, so the rename stays on one file system), which is then renamed over it.
// Used for results, progress files, job files and the daemon's port file.
#pragma once

#include <filesystem>
#include <string>

namespace wetgran::support {

// Throws std::runtime_error (cannot write the temporary file) or std::filesystem::filesystem_error (cannot
// rename it); the target is then unchanged.
void write_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace wetgran::support
