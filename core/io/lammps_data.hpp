#pragma once
// LAMMPS data files, atom_style atomic (the read_data / write_data format).
//
//   <title line>
//
//   32 atoms
//   2 atom types
//
//   0 5.65 xlo xhi                  likewise ylo yhi, zlo zhi
//
//   Masses
//
//   1 1                             one type per distinct mass, ascending
//
//   Atoms # atomic
//
//   1 1 0.01 -0.03 0.02             id type x y z [ix iy iz]
//
//   Velocities
//
//   1 0.04 -0.01 0.02               id vx vy vz
//
// Mapping to molten:
// - LAMMPS ids start at 1, molten's at 0: the writer writes id + 1 and the
//   reader stores id - 1, so a round trip keeps molten's ids.
// - The writer makes one atom type per distinct mass, numbered by ascending
//   mass; materials are not written. The reader gives every particle its
//   type's mass and material 0.
// - psi (thermal energy) and temperature have no place in atom_style atomic and
//   are not written: write XYZ (xyz.hpp) beside it to keep them. A read store has psi 0.
// - A data file holds no boundary conditions (those are the input script's
//   `boundary` command), so the reader takes them as an argument, by default
//   periodic as LAMMPS' default `boundary p p p`. Along an open axis the writer
//   widens the bounds to enclose every particle (hi just above the outermost),
//   since LAMMPS refuses atoms outside lo <= x < hi of a non-periodic box;
//   along a periodic axis positions are written as they are and LAMMPS wraps them.
// - Image flags, when present, are checked and dropped: the positions are used
//   as written, and molten wraps periodic coordinates itself.
//
// Reals are written in the shortest form that reads back to the same double,
// so write then read is exact for ids, positions, velocities and masses.

#include <array>
#include <filesystem>
#include <vector>

#include "box.hpp"
#include "frame.hpp"
#include "particle_store.hpp"

namespace molten::io {

struct LammpsData {
  ParticleStore store;
  Box box;
  std::vector<double> type_masses;  // type_masses[t - 1] is the mass of LAMMPS atom type t
};

// Writes the frame atomically (write_atomically); throws FileError.
void write_lammps_data(const std::filesystem::path& path, const FrameView& frame);

// Reads files written by write_lammps_data or by LAMMPS' write_data for
// atom_style atomic: comments after '#', blank lines, sections in any order,
// "Pair Coeffs", "PairIJ Coeffs" and "Atom Type Labels" sections (skipped),
// topology counts of zero. Masses and Atoms are required, Velocities optional
// (zero). Throws FileError when the file cannot be opened and ParseError naming
// the file and line for anything malformed or outside atom_style atomic.
LammpsData read_lammps_data(const std::filesystem::path& path,
                            std::array<bool, 3> periodic = {true, true, true});

}  // namespace molten::io
