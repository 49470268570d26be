"""CLI subcommands: each module has ``register(subparsers)`` that adds its parser and sets
``handler`` to a function ``(args) -> int``."""

from zonetraj.commands import analyze, check, info, make_model, plan, run

COMMANDS = [run, info, make_model, analyze, plan, check]
