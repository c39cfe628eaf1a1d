#include "core/output_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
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

}  // namespace falconry
