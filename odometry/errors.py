"""Errors a user can fix: a bad parameter, profile, scenario or port.

Every package of the project raises subclasses of :class:`ConfigError` for bad input, so the
command line can print one clear line (and exit 2) instead of a traceback.
"""


class ConfigError(ValueError):
    """An input the user supplied is wrong; the message names what and where."""
