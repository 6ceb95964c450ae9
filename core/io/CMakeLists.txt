# Output and input file formats; sources are added to molten_core.
