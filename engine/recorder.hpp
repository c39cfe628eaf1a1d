// Recording snapshots to CSV at the full haptic rate without blocking the
// loop: the haptic thread pushes into a lock-free ring, a writer thread drains
// it to the file. stop() returns once every recorded row is on disk, so
// nothing recorded is lost when a run ends or is interrupted.
#pragma once

#include <atomic>
#include <filesystem>
#include <functional>
#include <initializer_list>
#include <fstream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "core/image.hpp"
#include "core/status.hpp"
#include "core/exchange.hpp"
#include "engine/snapshot.hpp"

namespace falconry::engine {

// Cuts a CSV after its last whole line (a write that failed mid-row); the
// number of whole rows, the header not counted. `cut_error`, when given, is
// why a cut row could not be cut (the file read-only), or empty.
std::uint64_t keep_whole_lines(const std::filesystem::path& csv, std::string* cut_error = nullptr);

// Closes a CSV of `rows` rows written through `f`; when a write failed, cuts
// it after its last whole line and says why the write failed (`error_number`,
// the errno of the first failed write, when known) and how many of the rows
// it holds (`kept`, when given, counts them either way).
Status close_csv(std::ofstream& f, const std::filesystem::path& csv, std::uint64_t rows, std::uint64_t* kept = nullptr,
                 int error_number = 0);
// A whole CSV: `header` (its newline included), then `row(f, i)` for each of
// `rows` rows at 9 significant digits, closed as close_csv closes it; a file
// that cannot be opened is said.
Status write_csv(const std::filesystem::path& csv, const char* header, std::size_t rows,
                 const std::function<void(std::ostream&, std::size_t)>& row);
// A run's results: its figure first (on a disk that fills, the figure, a
// tenth of the CSV's size, is what is kept), then its CSV as write_csv writes
// it; each file written is said on `out`, and a failure of either does not
// cost the other (both are in the status).
Status write_figure_and_csv(const std::filesystem::path& png, const Image& figure, const std::filesystem::path& csv,
                            const char* header, std::size_t rows,
                            const std::function<void(std::ostream&, std::size_t)>& row, std::ostream& out);

// A small text file (a run's summary), said on `out` when written; a failure
// is added to `so_far` (the figure's and the CSV's) rather than replacing it.
Status write_summary(const std::filesystem::path& path, const std::string& text, const Status& so_far,
                     std::ostream& out);

class Recorder {
 public:
  // 2^15 rows: half a minute at 1 kHz of slack for a stalled disk
  static constexpr std::size_t kRingRows = 1 << 15;

  // columns: what each CSV column reads from a snapshot (snapshot_fields(),
  // and a scene's parameters and view). keep_every: also keep every Nth row
  // in memory (for a plot), at most keep_max. An empty `csv`: no file, the
  // rows are only kept.
  Recorder(const std::filesystem::path& csv, std::vector<SnapshotField> columns, Status& status,
           std::size_t keep_every = 0, std::size_t keep_max = 20000);
  // columns by name from snapshot_fields(); no names: all of them
  Recorder(const std::filesystem::path& csv, std::initializer_list<std::string> fields, Status& status,
           std::size_t keep_every = 0, std::size_t keep_max = 20000);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // real-time: never blocks; false (and counted as a lost row) when the ring is full
  bool record(const HapticSnapshot& s) { return ring_->push(s); }
  // the same, for a producer that waits and offers the row again when the
  // ring is full: nothing is counted lost
  bool try_record(const HapticSnapshot& s) { return ring_->try_push(s); }

  // writes what is left, closes the file
  Status stop();

  std::uint64_t written() const { return written_.load(); }
  std::uint64_t dropped() const { return ring_->dropped(); }
  const std::vector<HapticSnapshot>& kept() const { return kept_; }

 private:
  void drain();
  void write_row(const HapticSnapshot& s);
  void open(Status& status);

  std::unique_ptr<SpscRing<HapticSnapshot, kRingRows>> ring_;
  std::vector<SnapshotField> columns_;
  std::filesystem::path path_;
  std::ofstream file_;
  int write_errno_ = 0;  // the errno of the first write that failed (the writer thread's, read after it ends)
  std::thread writer_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::uint64_t> written_{0};
  std::size_t keep_every_;
  std::size_t keep_max_;
  std::vector<HapticSnapshot> kept_;
  bool stopped_ = false;
};

}  // namespace falconry::engine
