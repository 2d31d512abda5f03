#include "heliflex/shm_files.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <set>
#include <vector>

namespace heliflex {

int remove_stale_shm_files(const std::string& dir, double min_age_s) {
  namespace fs = std::filesystem;
  auto starts = [](const std::string& n, const char* p) { return n.rfind(p, 0) == 0; };
  std::vector<std::string> candidates;
  std::error_code ec;
  const std::time_t now = std::time(nullptr);
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (!starts(n, "fastrtps_") && !starts(n, "sem.fastrtps_") && !starts(n, "fast_datasharing_"))
      continue;
    struct stat st {};
    if (::lstat(e.path().c_str(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_uid != ::geteuid())
      continue;
    // A file just made may not be mapped yet by the process that made it.
    if (static_cast<double>(now - std::max(st.st_mtime, st.st_ctime)) < min_age_s) continue;
    candidates.push_back(e.path().string());
  }
  if (candidates.empty()) return 0;
  // Every file of the folder that a process maps (segments, port rings, named semaphores).
  std::set<std::string> mapped;
  const std::string prefix = dir + "/";
  for (const auto& p : fs::directory_iterator("/proc", ec)) {
    const std::string pid = p.path().filename().string();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    // A process whose maps cannot be read (another user's; a container's init) cannot use
    // these files: Fast DDS makes them writable by their owner only (mode 0644).
    std::ifstream in(p.path() / "maps");
    if (!in) continue;
    std::string line;
    while (std::getline(in, line)) {
      const auto at = line.find(prefix);
      if (at == std::string::npos) continue;
      std::string f = line.substr(at);
      if (const auto d = f.find(" (deleted)"); d != std::string::npos) f.resize(d);
      mapped.insert(f);
    }
  }
  // A segment's existence lock (<segment>_el): its owner holds an flock on it while it lives,
  // from before the segment exists until after it is gone.
  auto lock_held = [](const std::string& lock_file) {
    const int fd = ::open(lock_file.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return false;
    const bool held = ::flock(fd, LOCK_EX | LOCK_NB) != 0;
    ::close(fd);
    return held;
  };
  auto ends_with_el = [](const std::string& f) {
    return f.size() > 3 && f.compare(f.size() - 3, 3, "_el") == 0;
  };
  int removed = 0;
  for (const auto& f : candidates) {
    const bool is_lock = ends_with_el(f);
    const std::string segment = is_lock ? f.substr(0, f.size() - 3) : f;
    const bool stale = mapped.count(segment) == 0 && !lock_held(is_lock ? f : f + "_el");
    if (stale && ::unlink(f.c_str()) == 0) ++removed;
  }
  return removed;
}

}  // namespace heliflex
