"""Cells: a cycle of task points under a takt time — the moves' energy–time fronts, the
energy-optimal split of the takt time over the moves, the cycle as one motion law replayed in
MuJoCo, and its report (``zonetraj cell CELL.toml``)."""
