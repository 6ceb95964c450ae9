// molten_bench: the Google Benchmark suite (docs/performance.md).
//
// Besides the --benchmark_* flags it takes:
//   --molten_sizes=20,40,80     FCC cells per side (32k, 256k, 2M particles)
//   --molten_threads=1,2        OpenMP thread counts (default: 1 and omp_get_max_threads())
//   --molten_steps=200          steps per whole-step measurement
//   --molten_step_2m            also the whole step at 2M (not run by default: minutes)
//   --molten_step_force         also the whole step with heat off (step/verlet: LAMMPS' work)
//   --molten_skins=0.1,0.2,0.3  the skin study: the whole step after the lattice's collapse, at
//                               each skin (step_skin, bench_step.cpp; not run by default)
//   --molten_skin_warmup=2000   steps run untimed before the study's window of --molten_steps,
//                               once per size (at 256k about two minutes)
//   --molten_pin_1thread[=CPU]  runs every one-thread benchmark (the serial reference included)
//                               on one CPU, by default the first this process may use; the
//                               others run as they would without it (perf/ab.sh sets it)
// --benchmark_min_time and --benchmark_repetitions on the command line replace
// the per-benchmark MinTime and Repetitions set here.

#include <benchmark/benchmark.h>
#include <omp.h>
#include <sched.h>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "perf/bench_common.hpp"
#include "perf/workload.hpp"

namespace molten::perf {

std::string size_tag(int cells) { return "N:" + std::to_string(4L * cells * cells * cells); }
std::string thread_tag(int threads) { return "omp:" + std::to_string(threads); }
std::string skin_tag(double skin) {
  char tag[32];
  std::snprintf(tag, sizeof(tag), "skin:%g", skin);
  return tag;
}

void configure(benchmark::internal::Benchmark* b, const Options& options, double min_time) {
  b->UseRealTime()->Unit(benchmark::kMillisecond);
  if (options.per_benchmark_min_time && min_time > 0.0) b->MinTime(min_time);
  if (options.per_benchmark_repetitions) b->Repetitions(kRepetitions)->DisplayAggregatesOnly(true);
}

namespace {

bool starts_with(const char* arg, std::string_view prefix) { return std::string_view(arg).starts_with(prefix); }

[[noreturn]] void usage_error(const std::string& message) {
  std::fprintf(stderr, "molten_bench: %s\n", message.c_str());
  std::exit(2);
}

// The whole number `text` of option `option`, in [least, most].
long parse_number(std::string_view option, std::string_view text, long least, long most) {
  long value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || (error != std::errc{} && error != std::errc::result_out_of_range) ||
      end != text.data() + text.size()) {
    usage_error(std::string(option) + ": '" + std::string(text) + "' is not a whole number");
  }
  if (error == std::errc::result_out_of_range || value < least || value > most) {
    usage_error(std::string(option) + ": " + std::string(text) + " is outside " + std::to_string(least) + ".." +
                std::to_string(most));
  }
  return value;
}

// The items of a comma-separated list, each read by parse(item).
template <class Parse>
auto parse_items(std::string_view option, std::string_view text, const char* example, Parse parse) {
  if (text.empty() || text.back() == ',') {
    usage_error(std::string(option) + "=" + std::string(text) + ": give a list such as " + example);
  }
  std::vector<decltype(parse(std::string()))> values;
  std::stringstream in{std::string(text)};
  std::string item;
  while (std::getline(in, item, ',')) values.push_back(parse(item));
  return values;
}

// A comma-separated list of whole numbers in [1, most] (--molten_sizes, --molten_threads).
std::vector<int> parse_list(std::string_view option, std::string_view text, long most) {
  return parse_items(option, text, "20,40",
                     [&](const std::string& item) { return static_cast<int>(parse_number(option, item, 1, most)); });
}

// A comma-separated list of decimals in (0, most] (--molten_skins).
std::vector<double> parse_decimal_list(std::string_view option, std::string_view text, double most) {
  return parse_items(option, text, "0.1,0.2", [&](const std::string& item) {
    double value = 0.0;
    const auto [end, error] = std::from_chars(item.data(), item.data() + item.size(), value);
    if (item.empty() || (error != std::errc{} && error != std::errc::result_out_of_range) ||
        end != item.data() + item.size()) {
      usage_error(std::string(option) + ": '" + item + "' is not a decimal number");
    }
    // NaN fails both comparisons.
    if (error == std::errc::result_out_of_range || !(value > 0.0 && value <= most)) {
      char bound[32];
      std::snprintf(bound, sizeof(bound), "%g", most);
      usage_error(std::string(option) + ": " + item + " is outside (0, " + bound + "]");
    }
    return value;
  });
}

// Two skins that print alike would give two benchmarks one name.
void require_distinct_names(const std::vector<double>& skins) {
  for (std::size_t a = 0; a < skins.size(); ++a) {
    for (std::size_t b = 0; b < a; ++b) {
      if (skin_tag(skins[a]) == skin_tag(skins[b])) {
        usage_error("--molten_skins: " + skin_tag(skins[a]).substr(5) + " is given twice");
      }
    }
  }
}

// 4 n^3 particles must be indexable by the lists' 32-bit indices.
constexpr long kMaxCells = 1023;
constexpr long kMaxThreads = 4096;
// Skins in units of r_o. At a size whose box is too small for r_b + skin,
// that skin's benchmark ends with an error and the others run.
constexpr double kMaxSkin = 1.0;

// The CPU that --molten_pin_1thread[=CPU] names; `value` is what follows the
// option's name ("" or "=3"). It must be one this process may run on.
int pin_cpu(std::string_view value) {
  cpu_set_t allowed;
  CPU_ZERO(&allowed);
  if (sched_getaffinity(0, sizeof(allowed), &allowed) != 0) {
    usage_error("--molten_pin_1thread: cannot read this process's CPU mask");
  }
  std::string cpus;
  int first = -1;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (!CPU_ISSET(c, &allowed)) continue;
    if (first < 0) first = c;
    cpus += (cpus.empty() ? "" : ",") + std::to_string(c);
  }
  if (value.empty()) return first;
  const long cpu = parse_number("--molten_pin_1thread", value.substr(1), 0, CPU_SETSIZE - 1);
  if (!CPU_ISSET(static_cast<int>(cpu), &allowed)) {
    usage_error("--molten_pin_1thread=" + std::to_string(cpu) + ": this process may run only on CPUs " + cpus);
  }
  return static_cast<int>(cpu);
}

// Takes the --molten_* arguments out of argv; notes whether --benchmark_min_time is set.
Options parse_options(int& argc, char** argv) {
  Options o;
  o.max_threads = omp_get_max_threads();
  o.sizes = {kCells32k, kCells256k, kCells2M};
  o.threads = {1};
  if (o.max_threads > 1) o.threads.push_back(o.max_threads);
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (starts_with(a, "--molten_sizes=")) {
      o.sizes = parse_list("--molten_sizes", a + std::strlen("--molten_sizes="), kMaxCells);
    } else if (starts_with(a, "--molten_threads=")) {
      o.threads = parse_list("--molten_threads", a + std::strlen("--molten_threads="), kMaxThreads);
    } else if (starts_with(a, "--molten_steps=")) {
      o.steps = parse_number("--molten_steps", a + std::strlen("--molten_steps="), 1, 1'000'000'000);
    } else if (std::string_view(a) == "--molten_step_2m") {
      o.step_2m = true;
    } else if (std::string_view(a) == "--molten_step_force") {
      o.step_force = true;
    } else if (starts_with(a, "--molten_skins=")) {
      o.skins = parse_decimal_list("--molten_skins", a + std::strlen("--molten_skins="), kMaxSkin);
      require_distinct_names(o.skins);
    } else if (starts_with(a, "--molten_skin_warmup=")) {
      o.skin_warmup = parse_number("--molten_skin_warmup", a + std::strlen("--molten_skin_warmup="), 0, 1'000'000'000);
    } else if (std::string_view(a) == "--molten_pin_1thread" || starts_with(a, "--molten_pin_1thread=")) {
      o.pin_cpu = pin_cpu(std::string_view(a).substr(std::strlen("--molten_pin_1thread")));
    } else {
      if (starts_with(a, "--benchmark_min_time")) o.per_benchmark_min_time = false;
      if (starts_with(a, "--benchmark_repetitions")) o.per_benchmark_repetitions = false;
      argv[out++] = argv[i];
    }
  }
  argc = out;
  argv[argc] = nullptr;
  return o;
}

}  // namespace
}  // namespace molten::perf

int main(int argc, char** argv) {
  using namespace molten::perf;
  const Options options = parse_options(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  benchmark::AddCustomContext("omp_max_threads", std::to_string(options.max_threads));
  std::string threads;
  for (int t : options.threads) {
    if (!threads.empty()) threads += ',';
    threads += std::to_string(t);
  }
  benchmark::AddCustomContext("molten_threads", threads);
  benchmark::AddCustomContext("molten_steps", std::to_string(options.steps));
  pin_single_thread_runs(options.pin_cpu);
  benchmark::AddCustomContext("molten_pin_1thread",
                              options.pin_cpu < 0 ? "off" : "CPU " + std::to_string(options.pin_cpu));
  if (!options.skins.empty()) {
    benchmark::AddCustomContext("molten_skin_warmup", std::to_string(options.skin_warmup));
  }
  const WorkloadParameters p;
  benchmark::AddCustomContext("workload", "FCC r_o=1, lattice_box, default PairModel, skin " + std::to_string(p.skin) +
                                              ", jitter " + std::to_string(p.jitter) + ", psi 0..3 sinusoidal");

  register_neighbour_benchmarks(options);
  register_kernel_benchmarks(options);
  register_step_benchmarks(options);
  register_stability_benchmarks(options);
  register_cluster_benchmarks(options);
  register_machine_benchmarks(options);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
