#pragma once
// Extended XYZ, the text format OVITO and ASE read: one frame per file.
//
//   32
//   Lattice="Lx 0 0 0 Ly 0 0 0 Lz" Origin="x0 y0 z0" Properties=id:I:1:pos:R:3:velo:R:3:psi:R:1:temperature:R:1 pbc="T T F" Time=0.5 Step=100
//   <id> <x> <y> <z> <vx> <vy> <vz> <psi> <theta>      one line per particle
//
// Lattice holds the three cell vectors (orthorhombic: a diagonal matrix of the
// box lengths); Origin is the box's lo corner (an OVITO key; ASE keeps it in
// atoms.info). "velo" is the name OVITO maps to its Velocity property.
// temperature is theta = psi / (sigma m), eq. 6.5, for viewing only.
//
// Reals are written in the shortest form that reads back to the same double,
// so write then read is exact for ids, positions, velocities and psi. The box
// comes back as lo = Origin, hi = Origin + L, which is hi itself whenever
// hi - lo is exact (e.g. lo = 0). Masses and materials are not in the file: a
// read store has mass 1 and material 0.

#include <filesystem>

#include "box.hpp"
#include "frame.hpp"
#include "particle_store.hpp"

namespace molten::io {

struct XyzFrame {
  ParticleStore store;
  Box box;
  long step = 0;
  double time = 0.0;
};

// Writes the frame atomically (write_atomically); throws FileError.
void write_xyz(const std::filesystem::path& path, const FrameView& frame);

// Reads one frame as write_xyz writes it, or as OVITO and ASE do: Lattice must
// be present and diagonal; pbc defaults to "T T T" as in ASE; Properties must hold pos:R:3
// and may hold id:I:1 (else ids 0, 1, ... in file order), velo:R:3 and psi:R:1
// (else zero); other columns, temperature among them, are skipped. Ids must be
// non-negative and unique. Throws FileError when the file cannot be opened and
// ParseError naming the file and line for anything malformed.
XyzFrame read_xyz(const std::filesystem::path& path);

}  // namespace molten::io
