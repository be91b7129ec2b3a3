"""The proofs' default time limit, apart from the solver so that the CLI's help can show it
without loading z3."""

from __future__ import annotations

DEFAULT_TIMEOUT_S = 3.0
"""The time limit of one subsystem's proofs, all queries together (`--proof-timeout`)."""
