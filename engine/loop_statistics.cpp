#include "engine/loop_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace falconry::engine {

void DurationHistogram::add(Nanos d) {
  const std::int64_t ns = std::max<std::int64_t>(0, d.count());
  const auto bin = std::min<std::size_t>(static_cast<std::size_t>(ns / kBinNs), kBins - 1);
  ++bins_[bin];
  ++count_;
  max_ = std::max(max_, Nanos{ns});
  sum_ns_ += ns;
}

void DurationHistogram::clear() { *this = DurationHistogram{}; }

Nanos DurationHistogram::quantile(double q) const {
  if (count_ == 0) return Nanos{0};
  const auto rank = static_cast<std::uint64_t>(std::ceil(std::clamp(q, 0.0, 1.0) * double(count_)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < kBins; ++i) {
    seen += bins_[i];
    if (seen >= std::max<std::uint64_t>(rank, 1)) {
      // the last bin is open-ended: report the real maximum there
      return i + 1 == kBins ? max_ : std::min(max_, Nanos{static_cast<std::int64_t>(i + 1) * kBinNs});
    }
  }
  return max_;
}

Nanos DurationHistogram::mean() const {
  return count_ ? Nanos{static_cast<std::int64_t>(sum_ns_ / count_)} : Nanos{0};
}

void LoopStatistics::record(Nanos deadline, Nanos start, Nanos compute) {
  if (ticks_ == 0) {
    first_start_ = start;
  } else {
    const Nanos period = start - last_start_;
    period_error_.add(period > period_ ? period - period_ : period_ - period);
    period_max_ = std::max(period_max_, period);
  }
  compute_.add(compute);
  if (start + compute > deadline + period_) ++overruns_;
  last_start_ = start;
  ++ticks_;
}

void LoopStatistics::clear() { *this = LoopStatistics(period_); }

LoopSummary LoopStatistics::summary() const {
  LoopSummary s;
  s.ticks = ticks_;
  s.elapsed_s = ticks_ > 1 ? to_seconds(last_start_ - first_start_) : 0.0;
  s.achieved_rate_hz = s.elapsed_s > 0 ? double(ticks_ - 1) / s.elapsed_s : 0.0;
  s.period_error_p50 = period_error_.quantile(0.5);
  s.period_error_p99 = period_error_.quantile(0.99);
  s.period_error_p999 = period_error_.quantile(0.999);
  s.period_error_max = period_error_.max();
  s.compute_p50 = compute_.quantile(0.5);
  s.compute_p99 = compute_.quantile(0.99);
  s.compute_max = compute_.max();
  s.period_max = period_max_;
  s.overruns = overruns_;
  return s;
}

std::string LoopSummary::to_string() const {
  auto us = [](Nanos d) { return double(d.count()) / 1000.0; };
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%llu ticks in %.3f s: %.1f Hz achieved; period error p50 %.1f us, p99 %.1f us, "
                "p99.9 %.1f us, max %.1f us (longest period %.1f us); compute p50 %.1f us, p99 %.1f us, "
                "max %.1f us; %llu overruns",
                static_cast<unsigned long long>(ticks), elapsed_s, achieved_rate_hz, us(period_error_p50),
                us(period_error_p99), us(period_error_p999), us(period_error_max), us(period_max), us(compute_p50),
                us(compute_p99), us(compute_max), static_cast<unsigned long long>(overruns));
  return buf;
}

std::string LoopSummary::to_string_untimed() const {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "%llu ticks in %.3f s of simulated time: %.1f Hz (the simulated clock is not timed: it runs as fast "
                "as it can)",
                static_cast<unsigned long long>(ticks), elapsed_s, achieved_rate_hz);
  return buf;
}

}  // namespace falconry::engine
