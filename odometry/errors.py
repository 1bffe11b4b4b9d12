"""Errors a user can fix: a bad parameter, profile, scenario or port.

Every package of the project raises subclasses of :class:`ConfigError` for bad input, so the
command line can print one clear line (and exit 2) instead of a traceback.
"""

import math


class ConfigError(ValueError):
    """An input the user supplied is wrong; the message names what and where."""


def require_number(owner: str, name: str, value: object, minimum: float, strict: bool) -> None:
    """Check that a parameter is a finite real number above a bound (bool is not a number).

    Args:
        owner: The parameter's section, for the message (``"speed"``).
        name: The parameter's name, for the message (``"window_s"``).
        value: The value to check.
        minimum: The bound.
        strict: ``value > minimum`` when True, ``value >= minimum`` when False.

    Raises:
        ConfigError: Naming ``owner.name`` and the value.
    """
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(f"{owner}.{name} must be a number, got {value!r}")
    ok = value > minimum if strict else value >= minimum
    if not (math.isfinite(value) and ok):
        op = ">" if strict else ">="
        raise ConfigError(f"{owner}.{name} must be {op} {minimum:g} and finite, got {value!r}")
