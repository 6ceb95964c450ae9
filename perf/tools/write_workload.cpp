// molten_workload: writes the standard benchmark workload (perf/workload.hpp)
// as a LAMMPS data file with molten's own writer, so that another code runs the
// very particles molten_bench times (perf/lammps_side_by_side.sh).
//
// usage: molten_workload CELLS FILE     CELLS FCC unit cells per side (20: 32,000 particles)

#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>

#include "core/io/lammps_data.hpp"
#include "perf/workload.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s CELLS FILE\n", argv[0]);
    return 2;
  }
  try {
    const int cells = std::stoi(argv[1]);
    if (cells < 1) throw std::invalid_argument("CELLS must be positive");
    const molten::perf::Workload w = molten::perf::make_workload(cells);
    molten::io::write_lammps_data(argv[2], molten::FrameView{w.store, w.box});
    std::printf("wrote %s: %zu particles; molten lists %zu neighbours (%.2f per particle)\n", argv[2], w.size(),
                w.list.pair_entries(), w.listed_pairs() / w.particles());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "molten_workload: %s\n", e.what());
    return 1;
  }
  return 0;
}
