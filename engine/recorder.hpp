// Recording snapshots to CSV at the full haptic rate without blocking the
// loop: the haptic thread pushes into a lock-free ring, a writer thread drains
// it to the file. stop() returns once every recorded row is on disk, so
// nothing recorded is lost when a run ends or is interrupted.
#pragma once

#include <atomic>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/status.hpp"
#include "core/exchange.hpp"
#include "engine/snapshot.hpp"

namespace falconry::engine {

class Recorder {
 public:
  // 2^16 rows: over a minute at 1 kHz of slack for a stalled disk
  static constexpr std::size_t kRingRows = 1 << 16;

  // fields: CSV columns by name (see snapshot_fields()); empty means all.
  // keep_every: also keep every Nth row in memory (for a plot), at most keep_max.
  Recorder(const std::filesystem::path& csv, const std::vector<std::string>& fields, Status& status,
           std::size_t keep_every = 0, std::size_t keep_max = 20000);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // real-time: never blocks; false (and counted) when the ring is full
  bool record(const HapticSnapshot& s) { return ring_->push(s); }

  // writes what is left, closes the file
  Status stop();

  std::uint64_t written() const { return written_.load(); }
  std::uint64_t dropped() const { return ring_->dropped(); }
  const std::vector<HapticSnapshot>& kept() const { return kept_; }

 private:
  void drain();
  void write_row(const HapticSnapshot& s);

  std::unique_ptr<SpscRing<HapticSnapshot, kRingRows>> ring_;
  std::vector<const SnapshotField*> columns_;
  std::filesystem::path path_;
  std::ofstream file_;
  std::thread writer_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> written_{0};
  std::size_t keep_every_;
  std::size_t keep_max_;
  std::vector<HapticSnapshot> kept_;
  bool stopped_ = false;
};

}  // namespace falconry::engine
