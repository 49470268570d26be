"""Machinery every stage shares: compiled evaluation of CasADi functions and its cache,
pickling without caches, and atomic file writes. Private to zonetraj: no stage's API."""
