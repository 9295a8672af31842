// The machine's 1, 5 and 15 minute load averages as /proc/loadavg has them ("? ? ?" when it
// cannot be read), for the benchmarks' tables: a wall figure means little without the load.
#pragma once

#include <fstream>
#include <string>

namespace cgrasp::test {

inline std::string load_average() {
  std::ifstream f("/proc/loadavg");
  std::string a = "?", b = "?", c = "?";
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

}  // namespace cgrasp::test
