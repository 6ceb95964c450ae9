# Output and input file formats; sources are added to molten_core.
target_sources(molten_core PRIVATE
  atomic_file.cpp
  checkpoint.cpp
  csv_table.cpp
  lammps_data.cpp
  vtk.cpp
  xyz.cpp)
