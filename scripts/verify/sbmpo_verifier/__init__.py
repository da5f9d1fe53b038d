"""sbmpo_verifier: an independent verifier of sbmpo rendezvous plans (no shared code).

Public API: ``verify(scenario, plan, **options) -> dict`` and ``InputError``; see core.py
for the checks and the report, and the other modules for each definition.
"""
from .core import DEFAULTS, verify
from .errors import InputError

__all__ = ["verify", "InputError", "DEFAULTS"]
