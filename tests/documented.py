"""The numbers README.md and docs/ print, read back so that tests hold them to what the code gives.

A documented number is rounded; it agrees with a computed value when the two differ by at most
one unit in its last printed digit (so a value on a rounding boundary does not flip the test).
"""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
_SUPERSCRIPTS = str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻", "0123456789-")
# A power of ten alone (10⁻¹²), or a decimal number, optionally times one (3.4·10⁻⁴); "−"
# (U+2212) is a minus too.
_EXPONENT = "[⁻⁰¹²³⁴⁵⁶⁷⁸⁹]+"
_POWER = re.compile(f"10({_EXPONENT})")
_NUMBER = re.compile(rf"10{_EXPONENT}|[-−]?\d+(?:\.\d+)?(?:·10{_EXPONENT})?")


def markdown_table(document: str, header: str) -> list[dict[str, str]]:
    """The rows of the first table in ``document`` (a path from the repository's root) whose
    header row starts with ``header``, each a dict from column title to cell text."""
    lines = (ROOT / document).read_text(encoding="utf-8").splitlines()
    start = next((i for i, line in enumerate(lines) if line.startswith(header)), None)
    if start is None:
        raise LookupError(f"{document} has no table whose header starts with {header!r}")
    titles = _cells(lines[start])
    rows = []
    for line in lines[start + 2:]:  # past the |---| line
        if not line.startswith("|"):
            break
        rows.append(dict(zip(titles, _cells(line))))
    return rows


def line_starting(document: str, prefix: str) -> str:
    """The first line of ``document`` that starts with ``prefix``."""
    lines = (ROOT / document).read_text(encoding="utf-8").splitlines()
    found = next((line for line in lines if line.startswith(prefix)), None)
    if found is None:
        raise LookupError(f"{document} has no line starting with {prefix!r}")
    return found


def bullets_after(document: str, prefix: str) -> list[str]:
    """The items of the first bullet list after the line of ``document`` that starts with
    ``prefix``, each with its wrapped continuation lines (indented) joined by spaces."""
    lines = (ROOT / document).read_text(encoding="utf-8").splitlines()
    start = next((i for i, line in enumerate(lines) if line.startswith(prefix)), None)
    if start is None:
        raise LookupError(f"{document} has no line starting with {prefix!r}")
    items: list[str] = []
    for line in lines[start + 1:]:
        if line.startswith("- "):
            items.append(line[2:].strip())
        elif items and line.startswith("  ") and line.strip():
            items[-1] += " " + line.strip()
        elif items:
            break
    return items


def _cells(line: str) -> list[str]:
    return [cell.strip() for cell in line.strip().strip("|").split("|")]


def numbers(text: str) -> list[str]:
    """Every number in ``text`` as printed ("3.4·10⁻⁴", "−0.3", "10.339")."""
    return _NUMBER.findall(text)


def value_of(printed: str) -> tuple[float, float]:
    """A documented number's value and the unit of its last printed digit."""
    if power_alone := _POWER.fullmatch(printed):  # a bound, not a rounded number
        return 10.0 ** int(power_alone[1].translate(_SUPERSCRIPTS)), 0.0
    mantissa, _, power = printed.replace("−", "-").partition("·10")
    exponent = int(power.translate(_SUPERSCRIPTS)) if power else 0
    decimals = len(mantissa.partition(".")[2])
    return float(mantissa) * 10.0 ** exponent, 10.0 ** (exponent - decimals)


def assert_as_printed(value: float, printed: str, what: str = "") -> None:
    """``value`` agrees with the documented number ``printed`` (see the module docstring)."""
    documented, unit = value_of(printed)
    assert abs(value - documented) <= unit * (1 + 1e-9), \
        f"{what}: computed {value:.6g}, the documentation prints {printed}"


def record_runs():
    """scripts/record_runs.py as a module: the documented runs' records and the text they give."""
    spec = importlib.util.spec_from_file_location("record_runs", ROOT / "scripts" / "record_runs.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
