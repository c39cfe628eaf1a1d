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
// (A folder's files checked ahead, hold_output_targets below, are held for
// the process' life instead.)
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

// Checks every file in `folder` as OutputTarget does, before a run moves
// anything (a plot's pipe was found after the whole run); the pipes with a
// reader are held open to the process' end, so their readers see no end
// before the run writes them.
Status hold_output_targets(const std::filesystem::path& folder);

}  // namespace falconry
