#include "core/output_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <memory>
#include <mutex>
#include <vector>
#include <string>
#include <utility>

namespace falconry {

OutputTarget::OutputTarget(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_fifo(path, ec)) return;
  // opened without blocking: ENXIO is a pipe with no reader
  fd_ = ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0 && errno == ENXIO) {
    // appended, not concatenated: GCC 12's -Wrestrict misreads "'" + string at -O3
    std::string message(1, '\'');
    message += path.string();
    message += "' is a named pipe that nothing reads: writing it would wait forever; remove it, start its reader "
               "first, or choose another --out";
    status_ = Status::error(std::move(message));
  }
  // any other failure is the following open's to say
}

OutputTarget::~OutputTarget() {
  if (fd_ >= 0) ::close(fd_);
}

Status hold_output_targets(const std::filesystem::path& folder) {
  static std::mutex mutex;
  static std::vector<std::unique_ptr<OutputTarget>> held;
  const std::lock_guard lock(mutex);
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    if (!entry.is_fifo(ec)) continue;
    auto target = std::make_unique<OutputTarget>(entry.path());
    if (!target->status()) return target->status();
    held.push_back(std::move(target));
  }
  return Status::ok();
}

}  // namespace falconry
