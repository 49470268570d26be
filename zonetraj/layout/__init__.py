"""Where to put the arm: a cell's base placement searched by planned cycle energy, with the
zone as the cheap predictor (docs/layout.md)."""
