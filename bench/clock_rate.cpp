// The core's clock rate, for turning timings into cycles (docs/md.md, "Why fewer instructions
// have not meant more speed"): a chain of dependent integer adds retires one per cycle on any
// x86-64 core, so adds per second is cycles per second. The machine has no hardware counters
// (perf reports none), hence this.
//
//   build/bench/clock_rate          (prints GHz; median of 5 runs of 2·10⁹ adds)

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <vector>

int main() {
  constexpr std::int64_t adds = 2'000'000'000;
  std::vector<double> rates;
  std::uint64_t x = 1;
  for (int run = 0; run < 5; ++run) {
    const auto start = std::chrono::steady_clock::now();
    for (std::int64_t i = 0; i < adds; ++i) {
#if defined(__x86_64__)
      asm volatile("add $1, %0" : "+r"(x));  // one dependent add the compiler cannot fold
#else
      x = x + 1;
#endif
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    rates.push_back(static_cast<double>(adds) / seconds / 1e9);
  }
  std::sort(rates.begin(), rates.end());
  std::printf("%.2f GHz (median of 5 runs; range %.2f-%.2f)\n", rates[2], rates.front(),
              rates.back());
  return static_cast<int>(x & 1U) - 1;  // x = 1 + 5·adds is odd: exit code 0
}
