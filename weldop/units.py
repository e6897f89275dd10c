"""Number formatting at the edges (RAPID, CSV, JSON): mm and degrees, fixed decimals.

One place, so that a CSV row shows exactly the numbers its RAPID target holds.
"""

from __future__ import annotations

import math

MM_DECIMALS = 3
QUAT_DECIMALS = 6
DEG_DECIMALS = 4


def fixed(value: float, decimals: int) -> str:
    """``value`` with ``decimals`` decimals; never prints -0.000."""
    text = f"{value:.{decimals}f}"
    if text.startswith("-") and float(text) == 0.0:
        text = text[1:]
    return text


def mm(metres: float) -> str:
    return fixed(metres * 1000.0, MM_DECIMALS)


def quat(component: float) -> str:
    return fixed(component, QUAT_DECIMALS)


def deg(radians: float) -> str:
    return fixed(math.degrees(radians), DEG_DECIMALS)


def num(value: float, decimals: int = 3) -> str:
    """A plain number, trailing zeros dropped (RAPID num fields such as 0.5 or 12)."""
    text = fixed(value, decimals)
    if "." in text:
        text = text.rstrip("0").rstrip(".")
    return text
