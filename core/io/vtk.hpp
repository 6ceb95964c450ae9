#pragma once
// Legacy VTK, ASCII POLYDATA: the particles as points with one vertex cell each
// (so ParaView draws them without a Glyph filter), and per-point data
//
//   temperature  scalars, theta = psi / (sigma m), eq. 6.5; first, so viewers colour by it
//   psi          scalars, thermal energy
//   id           vtktypeint64 scalars (molten's particle id, stable across reordering)
//   velocity     vectors
//
// Readers that keep only the first SCALARS block unless told otherwise (plain
// vtkPolyDataReader) see temperature alone; ParaView's legacy reader reads all.
// The dataset carries TIME and CYCLE field data (the frame's time and step),
// which ParaView shows as the data time. File version 3.0: the VERTICES block
// is "1 i" per point, the layout every VTK reader since 4.x accepts. Reals are
// written in the shortest form that reads back to the same double.
//
// molten does not read VTK; xyz.hpp and lammps_data.hpp are the formats to
// restart from.

#include <filesystem>

#include "frame.hpp"

namespace molten::io {

// Writes the frame atomically (write_atomically); throws FileError.
void write_vtk(const std::filesystem::path& path, const FrameView& frame);

}  // namespace molten::io
