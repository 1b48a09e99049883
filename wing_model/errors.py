# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""User-facing errors: reported as one line, never as a traceback."""


class UserError(Exception):
    """
    A mistake in user input (flag, parameter, file).

    The message names what and what is allowed.
    """


class ConfigError(UserError):
    """A configuration file is missing, malformed or has a bad value."""
