"""Machinery every stage shares: compiled evaluation of CasADi functions and its cache,
pickling without caches, and atomic file writes. Private to zonetraj, except ``save_png``,
which the public API re-exports as ``zonetraj.save_png``."""
