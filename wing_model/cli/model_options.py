# Copyright 2026 wing_model developers
# SPDX-License-Identifier: Apache-2.0

"""
Command-line flags that override one-word model choices of the defaults file (``model.<key>``).

One table for every subcommand that evaluates the wing, so a flag has the same name, help and check
everywhere: ``--retraction-model fold|sweep`` and ``--hydro-model paper|unsteady``
(``aquatic``, ``chart``, ``mission-energy``, ``optimize``, ``reproduce``) and ``--profile-power
paper|pennycuick`` (``aerial``, ``chart``, ``mission-energy``, ``optimize``, ``reproduce``). The
allowed values are :data:`wing_model.config.CHOICES`.
"""

from __future__ import annotations

import dataclasses

from wing_model.config import CHOICES, require_choice

#: model key -> (flag, help text)
MODEL_FLAGS = {
    'retraction_model': (
        '--retraction-model',
        "how retraction beta enters the blade elements: fold (the paper's folded wing, "
        "projected span s cos beta) or sweep (tip rotated aft); default: the config's "
        'model.retraction_model',
    ),
    'hydro_model': (
        '--hydro-model',
        "blade-element hydrodynamics: paper (quasi-steady, eqs 6-7) or unsteady (the wake's lift "
        "deficiency: Theodorsen's C(k) per harmonic over a cycle, Wagner's indicial response in "
        "the graph); default: the config's model.hydro_model",
    ),
    'profile_power': (
        '--profile-power',
        'aerial profile power: paper (eq 24, grows as U^3) or pennycuick (constant (8.4/AR) P_am, '
        "Pennycuick's Flight); default: the config's model.profile_power",
    ),
}
#: the flags of the commands that evaluate the aquatic wing
AQUATIC = ('retraction_model', 'hydro_model')
#: the flags of the commands that evaluate both media (aquatic wing and aerial power)
BOTH_MEDIA = (*AQUATIC, 'profile_power')


def add_model_flags(parser, *keys: str) -> None:
    """Add the flags of ``keys`` (model keys of :data:`MODEL_FLAGS`) to an argparse parser."""
    for key in keys:
        flag, text = MODEL_FLAGS[key]
        parser.add_argument(
            flag,
            dest=key,
            metavar='MODEL',
            default=None,
            help=f'{text} ({", ".join(CHOICES[key])})',
        )


def apply_model_flags(args, defaults, *keys: str):
    """
    ``defaults`` (a :class:`wing_model.config.Defaults`) with the given flags' values in ``model``.

    A flag left out keeps the configured value; an unknown value is a one-line UserError naming the
    flag.
    """
    changes = {}
    for key in keys:
        value = getattr(args, key, None)
        if value is not None:
            changes[key] = require_choice(MODEL_FLAGS[key][0], value, CHOICES[key])
    if not changes:
        return defaults
    return dataclasses.replace(defaults, model=dataclasses.replace(defaults.model, **changes))


def model_flag_values(args, *keys: str) -> dict:
    """
    Return ``{model key: value}`` of the given flags that were set, each checked (UserError).

    For the graph commands, which pass them to every node as ``model.<key>`` parameters.
    """
    return {
        key: require_choice(MODEL_FLAGS[key][0], getattr(args, key), CHOICES[key])
        for key in keys
        if getattr(args, key, None) is not None
    }


def model_inputs(defaults) -> dict:
    """Return the one-word model choices in force, for the ``inputs`` of a ``--json`` report."""
    return {key: getattr(defaults.model, key) for key in CHOICES}
