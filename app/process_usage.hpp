#pragma once
// This process's CPU time and peak resident set so far (getrusage), for the benchmark lines of
// `v2vlp bridge --warmup` and `v2vlp localizer`.

#include <sys/resource.h>

namespace v2vlp::app {

struct ProcessUsage {
  double cpu_s = 0.0;         // user + system, every thread
  double peak_rss_mib = 0.0;  // the high-water mark of the resident set
};

inline ProcessUsage process_usage() {
  rusage u{};
  ProcessUsage p;
  if (getrusage(RUSAGE_SELF, &u) != 0) return p;
  p.cpu_s = static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
            static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
  p.peak_rss_mib = static_cast<double>(u.ru_maxrss) / 1024.0;  // Linux: KiB
  return p;
}

}  // namespace v2vlp::app
