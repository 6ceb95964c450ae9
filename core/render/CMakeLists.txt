# The engine's own PNG renderer; sources are added to molten_core.
