"""Machinery every stage shares: compiled evaluation of CasADi functions and its cache,
pickling without caches, atomic file writes, and wall time by stage. Private to zonetraj,
except ``save_png``, which the public API re-exports as ``zonetraj.save_png``."""
