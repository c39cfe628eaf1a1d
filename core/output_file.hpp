// Whether a file a run is about to write can be opened without hanging it.
#pragma once

#include <filesystem>

#include "core/status.hpp"

namespace falconry {

// Checks `path` before it is opened for writing, for as long as it lives. A
// named pipe nobody reads would block the open until someone does (a run hung
// before its first row): that is refused, with what to do. A pipe with a
// reader is held open until this goes, so the writer's own open follows before
// the reader could see an end. A device, a regular file or no file is fine.
class OutputTarget {
 public:
  explicit OutputTarget(const std::filesystem::path& path);
  ~OutputTarget();
  OutputTarget(const OutputTarget&) = delete;
  OutputTarget& operator=(const OutputTarget&) = delete;
  const Status& status() const { return status_; }

 private:
  int fd_ = -1;
  Status status_ = Status::ok();
};

}  // namespace falconry
