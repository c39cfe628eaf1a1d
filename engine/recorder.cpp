#include "engine/recorder.hpp"

#include "core/output_file.hpp"

#include <array>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ostream>

namespace falconry::engine {

Recorder::Recorder(const std::filesystem::path& csv, std::vector<SnapshotField> columns, Status& status,
                   std::size_t keep_every, std::size_t keep_max)
    : ring_(std::make_unique<SpscRing<HapticSnapshot, kRingRows>>()),
      columns_(std::move(columns)),
      path_(csv),
      keep_every_(keep_every),
      keep_max_(keep_max) {
  open(status);
}

Recorder::Recorder(const std::filesystem::path& csv, std::initializer_list<std::string> fields, Status& status,
                   std::size_t keep_every, std::size_t keep_max)
    : ring_(std::make_unique<SpscRing<HapticSnapshot, kRingRows>>()),
      path_(csv),
      keep_every_(keep_every),
      keep_max_(keep_max) {
  const auto& all = snapshot_fields();
  std::string missing;
  if (fields.size() == 0) {
    columns_ = all;
  } else if (!select_fields(all, std::vector<std::string>(fields), columns_, missing)) {
    std::string known;
    for (const SnapshotField& f : all) known += (known.empty() ? "" : ", ") + f.name;
    status = Status::error("cannot record '" + missing + "': not a snapshot field. Known: " + known);
    stopped_ = true;
    return;
  }
  open(status);
}

void Recorder::open(Status& status) {
  if (path_.empty()) {  // rows kept in memory only
    status = Status::ok();
    writer_ = std::thread([this] { drain(); });
    return;
  }
  const OutputTarget target(path_);
  if (!target.status()) {
    status = target.status();
    stopped_ = true;
    return;
  }
  errno = 0;
  file_.open(path_);
  if (!file_) {
    status = Status::error("cannot write '" + path_.string() + "'" +
                           (errno ? std::string(": ") + std::strerror(errno) : std::string()) +
                           "; choose another folder with --out");
    stopped_ = true;
    return;
  }
  for (std::size_t i = 0; i < columns_.size(); ++i) file_ << (i ? "," : "") << columns_[i].name;
  file_ << '\n';
  file_.precision(9);
  status = Status::ok();
  writer_ = std::thread([this] { drain(); });
}

Recorder::~Recorder() { (void)stop(); }

std::uint64_t keep_whole_lines(const std::filesystem::path& csv, std::string* cut_error) {
  if (cut_error) cut_error->clear();
  // a device (/dev/full) has no lines to keep, and may never end
  std::error_code regular;
  if (!std::filesystem::is_regular_file(csv, regular)) return 0;
  // read in pieces: the file may be gigabytes
  std::ifstream in(csv, std::ios::binary);
  std::array<char, 1 << 16> piece;
  std::uint64_t lines = 0, at = 0, keep = 0;
  while (in.read(piece.data(), piece.size()) || in.gcount() > 0) {
    const auto n = static_cast<std::size_t>(in.gcount());
    for (std::size_t k = 0; k < n; ++k) {
      if (piece[k] == '\n') {
        ++lines;
        keep = at + k + 1;
      }
    }
    at += n;
  }
  in.close();
  std::error_code ec;
  if (keep < at) std::filesystem::resize_file(csv, keep, ec);
  if (ec && cut_error) *cut_error = ec.message();
  return lines > 0 ? lines - 1 : 0;  // the header is no row
}

void Recorder::write_row(const HapticSnapshot& s) {
  if (!path_.empty()) {
    for (std::size_t i = 0; i < columns_.size(); ++i) {
      if (i) file_ << ',';
      file_ << columns_[i].get(s);
    }
    file_ << '\n';
    if (!file_ && !write_errno_) write_errno_ = errno ? errno : EIO;
  }
  const std::uint64_t n = written_.fetch_add(1) ;
  if (keep_every_ && n % keep_every_ == 0 && kept_.size() < keep_max_) kept_.push_back(s);
}

void Recorder::drain() {
  while (true) {
    const bool last_pass = stopping_.load(std::memory_order_acquire);
    while (auto s = ring_->pop()) write_row(*s);
    if (last_pass) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  file_.flush();
}

Status write_summary(const std::filesystem::path& path, const std::string& text, const Status& so_far,
                     std::ostream& out) {
  std::ofstream f(path);
  f << text;
  f.close();
  if (f) {
    out << "wrote " << path.string() << '\n';
    return so_far;
  }
  const std::string failed = "could not write '" + path.string() + "': " + std::strerror(errno) +
                             " (is the disk full? free some space or give another --out); the partial file was removed";
  std::error_code ec;
  std::filesystem::remove(path, ec);  // half a summary would read as a whole one
  return Status::error(so_far ? failed : so_far.message() + "; " + failed);
}

Status write_csv(const std::filesystem::path& csv, const char* header, std::size_t rows,
                 const std::function<void(std::ostream&, std::size_t)>& row) {
  std::ofstream f;
  {
    const OutputTarget target(csv);
    if (!target.status()) return target.status();
    f.open(csv);
  }
  if (!f) return Status::error("cannot write '" + csv.string() + "': " + std::strerror(errno));
  f << header << std::setprecision(9);
  int error_number = 0;
  for (std::size_t i = 0; i < rows; ++i) {
    row(f, i);
    if (!f && !error_number) error_number = errno;
  }
  return close_csv(f, csv, rows, nullptr, error_number);
}

Status write_figure_and_csv(const std::filesystem::path& png, const Image& figure, const std::filesystem::path& csv,
                            const char* header, std::size_t rows,
                            const std::function<void(std::ostream&, std::size_t)>& row, std::ostream& out) {
  const Status png_status = write_png(png, figure);
  if (png_status) out << "wrote " << png.string() << '\n';
  const Status csv_status = write_csv(csv, header, rows, row);
  if (csv_status) out << "wrote " << rows << " rows to " << csv.string() << '\n';
  if (!png_status) return csv_status ? png_status : Status::error(csv_status.message() + "; " + png_status.message());
  return csv_status;
}

Status close_csv(std::ofstream& f, const std::filesystem::path& csv, std::uint64_t rows, std::uint64_t* kept,
                 int error_number) {
  errno = 0;
  f.close();
  if (kept) *kept = rows;
  if (f) return Status::ok();
  if (!error_number) error_number = errno;
  // the stream stopped mid-row: cut the file after its last whole line, and count what is there
  std::string cut_error;
  const std::uint64_t whole = keep_whole_lines(csv, &cut_error);
  if (kept) *kept = whole;
  const std::string why = error_number ? std::strerror(error_number) : std::string("the write failed");
  return Status::error("writing '" + csv.string() + "' failed (" + why + "): it holds the first " +
                       std::to_string(whole) + " of " + std::to_string(rows) + " rows" +
                       (cut_error.empty() ? ", each whole"
                                          : ", then part of the next, which could not be cut off (" + cut_error + ")"));
}

Status Recorder::stop() {
  if (stopped_) return Status::ok();
  stopped_ = true;
  stopping_.store(true, std::memory_order_release);
  writer_.join();
  if (!path_.empty()) {
    std::uint64_t kept = 0;
    const Status s = close_csv(file_, path_, written_.load(), &kept, write_errno_);
    written_.store(kept);
    if (!s) return s;
  }
  if (ring_->dropped()) {
    return Status::error(std::to_string(ring_->dropped()) + " of " + std::to_string(written_.load() + ring_->dropped()) +
                         " rows could not be recorded to '" + path_.string() +
                         "': the writer did not keep up with the haptic loop. Record to a faster disk (or a "
                         "tmpfs such as /dev/shm), or fewer columns");
  }
  return Status::ok();
}

}  // namespace falconry::engine
