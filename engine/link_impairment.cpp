#include "engine/link_impairment.hpp"

#include <cmath>
#include <cstdio>

namespace falconry::engine {

std::string Impairment::describe() const {
  if (!any()) return "none";
  std::string s;
  char part[96];
  auto add = [&](const char* text) {
    if (!s.empty()) s += ", ";
    s += text;
  };
  if (delay_s > 0.0) {
    std::snprintf(part, sizeof part, "delay %g ms", 1e3 * delay_s);
    add(part);
  }
  if (jitter_s > 0.0) {
    std::snprintf(part, sizeof part, "jitter %g ms (exponential)", 1e3 * jitter_s);
    add(part);
  }
  if (loss > 0.0) {
    if (loss_burst > 1.0) std::snprintf(part, sizeof part, "loss %g %% (bursts of %g)", 100.0 * loss, loss_burst);
    else std::snprintf(part, sizeof part, "loss %g %%", 100.0 * loss);
    add(part);
  }
  if (reorder > 0.0) {
    std::snprintf(part, sizeof part, "reorder %g %% by %g ms", 100.0 * reorder, 1e3 * reorder_s);
    add(part);
  }
  return s;
}

std::string Impairment::check() const {
  auto bad = [](double v, double lo, double hi) { return !std::isfinite(v) || v < lo || v > hi; };
  if (bad(delay_s, 0.0, 10.0)) return "--delay-ms must be 0 to 10000";
  if (bad(jitter_s, 0.0, 1.0)) return "--jitter-ms must be 0 to 1000";
  if (bad(loss, 0.0, 0.9)) return "--loss must be 0 to 0.9 (a fraction of the packets)";
  if (bad(loss_burst, 1.0, 1000.0)) return "--loss-burst must be 1 to 1000 packets";
  if (bad(reorder, 0.0, 0.9)) return "--reorder must be 0 to 0.9 (a fraction of the packets)";
  if (bad(reorder_s, 0.0, 1.0)) return "--reorder-ms must be 0 to 1000";
  return {};
}

}  // namespace falconry::engine
