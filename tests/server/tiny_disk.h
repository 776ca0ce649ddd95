// TinyDisk: a small real file system (tmpfs, mounted for the test; needs root) that a test can fill to
// the last byte and free again, to drive the store into SQLITE_FULL the way a full disk does.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

namespace wgtest {

class TinyDisk {
 public:
  // Mounts a tmpfs of `bytes` at `where` (created); mounted() is false if mount is not permitted.
  TinyDisk(const std::filesystem::path& where, std::size_t bytes);
  ~TinyDisk();  // unmounts
  TinyDisk(const TinyDisk&) = delete;
  TinyDisk& operator=(const TinyDisk&) = delete;

  bool mounted() const { return mounted_; }
  const std::string& why_not() const { return why_not_; }  // when not mounted
  std::string file(const std::string& name) const { return (where_ / name).string(); }

  // Writes a filler file until the file system has no space left; returns the bytes written.
  std::size_t fill();
  // Removes the filler file.
  void free_space();

 private:
  std::filesystem::path where_;
  bool mounted_ = false;
  std::string why_not_;
};

}  // namespace wgtest
