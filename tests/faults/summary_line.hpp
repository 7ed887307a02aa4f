// The nodes log a summary line every 10 s and on stop ("... | dropped: ranges 7, stale rounds 2");
// the fault tests read the counters from the last one.
#pragma once

#include <cstdlib>
#include <string>

namespace uwb::test {

// The number right after the last "<key> " in `log`, or -1 when the key is not there.
inline long last_count(const std::string& log, const std::string& key) {
  const size_t at = log.rfind(key + " ");
  if (at == std::string::npos) return -1;
  const char* start = log.c_str() + at + key.size() + 1;
  char* end = nullptr;
  const long v = std::strtol(start, &end, 10);
  return end == start ? -1 : v;
}

}  // namespace uwb::test
