// Statistics of a periodic loop that a person can read: achieved rate, period
// error percentiles, compute time per tick, overruns. Histograms with fixed
// bins, so recording a tick allocates nothing.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/clock.hpp"

namespace falconry::engine {

// Percentiles from a histogram of 1 us bins up to 20 ms (anything longer in
// the last bin); the exact maximum is kept apart.
class DurationHistogram {
 public:
  static constexpr std::int64_t kBinNs = 1000;
  static constexpr std::size_t kBins = 20'000;

  void add(Nanos d);
  void clear();
  std::uint64_t count() const { return count_; }
  Nanos max() const { return max_; }
  // upper edge of the bin holding the q-quantile (q in [0, 1])
  Nanos quantile(double q) const;
  Nanos mean() const;

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  Nanos max_{0};
  long double sum_ns_ = 0;
};

struct LoopSummary {
  std::uint64_t ticks = 0;
  double elapsed_s = 0.0;
  double achieved_rate_hz = 0.0;
  Nanos period_error_p50{0}, period_error_p99{0}, period_error_p999{0}, period_error_max{0};
  Nanos compute_p50{0}, compute_p99{0}, compute_max{0};
  Nanos period_max{0};
  std::uint64_t overruns = 0;  // ticks whose work ran past the next deadline

  std::string to_string() const;
  // on a simulated clock: the ticks and their simulated time only (its
  // periods are exact and its compute time is not measured: zeros that read
  // as measurements)
  std::string to_string_untimed() const;
};

class LoopStatistics {
 public:
  explicit LoopStatistics(Nanos nominal_period) : period_(nominal_period) {}

  // one tick that started at `start` (its deadline was `deadline`) and whose
  // work took `compute`
  void record(Nanos deadline, Nanos start, Nanos compute);
  void clear();
  LoopSummary summary() const;
  Nanos nominal_period() const { return period_; }
  std::uint64_t overruns() const { return overruns_; }

 private:
  Nanos period_;
  DurationHistogram period_error_;  // |actual period - nominal|
  DurationHistogram compute_;
  Nanos first_start_{0};
  Nanos last_start_{0};
  Nanos period_max_{0};
  std::uint64_t ticks_ = 0;
  std::uint64_t overruns_ = 0;
};

}  // namespace falconry::engine
