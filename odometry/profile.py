"""Odometry profiles: the pipeline's stages and their parameters, stored as TOML.

Two profiles ship in ``odometry/profiles/``: ``paper`` (the paper's pipeline, with its fitted
calibrations) and ``default`` (counts integrated exactly, no ad-hoc filters). A profile file has
the sections below; every key is optional and falls back to the default profile's value, but an
unknown section or key, a wrong type or an impossible value is a :class:`ConfigError` naming the
file and the key.

.. code-block:: toml

    name = "paper"
    description = "..."
    [update]      # interval_s [s], 0 = every sample
    [speed]       # source = "counts" | "window", window_s [s]
    [rpm_map]     # left_gain, left_offset_rpm [rpm], right_gain, right_offset_rpm [rpm]
    [filters]     # equaliser (bool), equaliser_threshold_rad_s [rad/s], heading_gain [-]
    [integrator]  # method = "euler" | "midpoint" | "exact_arc", small_angle_rad [rad]
    [geometry]    # optional: any ChairGeometry field, e.g. wheel_separation_m [m]
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

from odometry.errors import ConfigError
from odometry.geometry import ChairGeometry
from odometry.integrators import METHODS, Integrator
from odometry.stages import (
    SPEED_SOURCES,
    Equaliser,
    HeadingGain,
    RpmMap,
    SpeedSource,
    UpdateInterval,
)

SHIPPED = ("default", "paper")


@dataclass(frozen=True, slots=True)
class Profile:
    """One odometry configuration: every stage of the pipeline with its parameters.

    Attributes:
        name: Short name (the file stem for shipped profiles).
        description: One line saying what the profile is for.
        update: Update interval stage.
        speed: Wheel-speed source stage.
        rpm_map: Per-wheel rpm calibration stage.
        equaliser: Left/right straight-line equaliser stage.
        heading_gain: Gain on the heading increment.
        integrator: Pose integration method.
        geometry: Chair geometry the profile was calibrated for, or None to use the caller's
            (or the nominal :class:`ChairGeometry`).
    """

    name: str = "default"
    description: str = ""
    update: UpdateInterval = field(default_factory=UpdateInterval)
    speed: SpeedSource = field(default_factory=SpeedSource)
    rpm_map: RpmMap = field(default_factory=RpmMap)
    equaliser: Equaliser = field(default_factory=Equaliser)
    heading_gain: HeadingGain = field(default_factory=HeadingGain)
    integrator: Integrator = field(default_factory=Integrator)
    geometry: ChairGeometry | None = None


# (section, key) -> (stage attribute of Profile, stage field, kind, constraint)
# kind: "number", "int", "bool", "str" or a tuple of allowed strings.
# constraint: (">", 0.0), (">=", 0.0) or None (any finite number).
_NUMBER_GT0 = ("number", (">", 0.0))
_SCHEMA: dict[str, dict[str, tuple[str, str, Any, Any]]] = {
    "update": {"interval_s": ("update", "interval_s", "number", (">=", 0.0))},
    "speed": {
        "source": ("speed", "kind", SPEED_SOURCES, None),
        "window_s": ("speed", "window_s", *_NUMBER_GT0),
    },
    "rpm_map": {
        "left_gain": ("rpm_map", "left_gain", *_NUMBER_GT0),
        "left_offset_rpm": ("rpm_map", "left_offset_rpm", "number", None),
        "right_gain": ("rpm_map", "right_gain", *_NUMBER_GT0),
        "right_offset_rpm": ("rpm_map", "right_offset_rpm", "number", None),
    },
    "filters": {
        "equaliser": ("equaliser", "enabled", "bool", None),
        "equaliser_threshold_rad_s": ("equaliser", "threshold_rad_s", "number", (">=", 0.0)),
        "heading_gain": ("heading_gain", "gain", *_NUMBER_GT0),
    },
    "integrator": {
        "method": ("integrator", "method", METHODS, None),
        "small_angle_rad": ("integrator", "small_angle_rad", *_NUMBER_GT0),
    },
}
_TOP = ("name", "description")
_GEOMETRY_INT = ("pulses_per_rev", "decoding")
_GEOMETRY_KEYS = tuple(f.name for f in dataclasses.fields(ChairGeometry))


def _check_value(where: str, key: str, value: Any, kind: Any, constraint: Any) -> Any:
    """Check one value; return it (ints become floats for number fields)."""
    got = f"got {value!r}"
    if isinstance(kind, tuple):
        if not isinstance(value, str) or value not in kind:
            options = ", ".join(f'"{k}"' for k in kind)
            raise ConfigError(f"{where} {key} must be one of {options}, {got}")
        return value
    if kind == "bool":
        if not isinstance(value, bool):
            raise ConfigError(f"{where} {key} must be true or false, {got}")
        return value
    if kind == "str":
        if not isinstance(value, str):
            raise ConfigError(f"{where} {key} must be a string, {got}")
        return value
    if kind == "int":
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{where} {key} must be a whole number, {got}")
        return value
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ConfigError(f"{where} {key} must be a number, {got}")
    if not math.isfinite(value):
        raise ConfigError(f"{where} {key} must be finite, {got}")
    if constraint is not None:
        op, bound = constraint
        if (op == ">" and not value > bound) or (op == ">=" and not value >= bound):
            raise ConfigError(f"{where} {key} must be {op} {bound:g}, {got}")
    return float(value)


def _table(source: str, data: dict, section: str) -> dict:
    table = data.get(section, {})
    if not isinstance(table, dict):
        raise ConfigError(f"{source}: [{section}] must be a table, got {table!r}")
    return table


def _unknown(where: str, unknown: set[str], known: Any) -> None:
    if unknown:
        expected = ", ".join(sorted(known))
        raise ConfigError(f"{where} unknown key {sorted(unknown)[0]!r}; expected one of {expected}")


def profile_from_dict(data: dict, source: str = "<profile>") -> Profile:
    """Build and validate a profile from a parsed TOML document.

    Args:
        data: The document, as ``tomllib`` returns it.
        source: Where it came from, for error messages (a file name).

    Returns:
        The validated profile.

    Raises:
        ConfigError: On an unknown section or key, a wrong type or an impossible value; the
            message names ``source``, the section and the key.
    """
    sections = set(_SCHEMA) | {"geometry"}
    for key, value in data.items():
        if key not in _TOP and key not in sections:
            raise ConfigError(
                f"{source}: unknown key {key!r}; expected one of "
                + ", ".join([*_TOP, *(f"[{s}]" for s in sorted(sections))])
            )
        if key in _TOP:
            _check_value(f"{source}:", key, value, "str", None)
    stages: dict[str, dict[str, Any]] = {}
    for section, keys in _SCHEMA.items():
        table = _table(source, data, section)
        where = f"{source}: [{section}]"
        _unknown(where, set(table) - set(keys), keys)
        for key, value in table.items():
            attr, name, kind, constraint = keys[key]
            stages.setdefault(attr, {})[name] = _check_value(where, key, value, kind, constraint)
    geometry = None
    if "geometry" in data:
        table = _table(source, data, "geometry")
        where = f"{source}: [geometry]"
        _unknown(where, set(table) - set(_GEOMETRY_KEYS), _GEOMETRY_KEYS)
        values = {
            key: _check_value(where, key, v, "int" if key in _GEOMETRY_INT else "number", None)
            for key, v in table.items()
        }
        try:
            geometry = ChairGeometry(**values)
        except ConfigError as exc:
            raise ConfigError(f"{source}: {exc}") from None
    base = Profile()
    built = {
        attr: dataclasses.replace(getattr(base, attr), **fields_)
        for attr, fields_ in stages.items()
    }
    return Profile(
        name=data.get("name", Path(source).stem),
        description=data.get("description", ""),
        geometry=geometry,
        **built,
    )


def load_profile(name_or_path: str | Path) -> Profile:
    """Load a shipped profile by name or a profile TOML file by path.

    Args:
        name_or_path: ``"paper"``, ``"default"``, or the path of a ``.toml`` file.

    Returns:
        The validated profile.

    Raises:
        ConfigError: The file is missing or unreadable, is not valid TOML, or fails validation.
    """
    if isinstance(name_or_path, str) and name_or_path in SHIPPED:
        source = f"{name_or_path}.toml"
        text = resources.files("odometry").joinpath("profiles", source).read_text("utf-8")
    else:
        path = Path(name_or_path)
        source = str(path)
        if not path.is_file():
            raise ConfigError(
                f"{source}: no such profile file (shipped profiles: {', '.join(SHIPPED)})"
            )
        try:
            text = path.read_text("utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise ConfigError(f"{source}: cannot read: {exc}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{source}: invalid TOML: {exc}") from None
    return profile_from_dict(data, source)


def profile_to_toml_dict(profile: Profile) -> dict[str, Any]:
    """The profile as a TOML-ready dict; :func:`profile_from_dict` reads it back unchanged.

    Args:
        profile: The profile to serialise.

    Returns:
        Nested dicts of str, int, float and bool only (write them with ``tomli_w.dumps``).
    """
    doc: dict[str, Any] = {"name": profile.name, "description": profile.description}
    for section, keys in _SCHEMA.items():
        doc[section] = {
            key: getattr(getattr(profile, attr), name) for key, (attr, name, _, _) in keys.items()
        }
    if profile.geometry is not None:
        doc["geometry"] = {key: getattr(profile.geometry, key) for key in _GEOMETRY_KEYS}
    return doc
