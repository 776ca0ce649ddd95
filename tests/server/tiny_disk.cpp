#include "tiny_disk.h"

#include <fcntl.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

namespace wgtest {

TinyDisk::TinyDisk(const std::filesystem::path& where, std::size_t bytes) : where_(where) {
  std::filesystem::create_directories(where_);
  const std::string options = "size=" + std::to_string(bytes) + ",mode=0755";
  if (::mount("tmpfs", where_.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, options.c_str()) == 0)
    mounted_ = true;
  else
    why_not_ = std::string("mount -t tmpfs: ") + std::strerror(errno);
}

TinyDisk::~TinyDisk() {
  if (mounted_) ::umount2(where_.c_str(), MNT_DETACH);
}

std::size_t TinyDisk::fill() {
  const std::string path = file("filler");
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return 0;
  std::size_t total = 0;
  // Large writes first, then single bytes, so that no byte is left.
  for (std::size_t chunk : {std::size_t{1} << 16, std::size_t{512}, std::size_t{1}}) {
    const std::vector<char> buf(chunk, 'x');
    for (;;) {
      const ssize_t n = ::write(fd, buf.data(), buf.size());
      if (n <= 0) break;
      total += static_cast<std::size_t>(n);
    }
  }
  ::fsync(fd);
  ::close(fd);
  return total;
}

void TinyDisk::free_space() { std::filesystem::remove(file("filler")); }

}  // namespace wgtest
