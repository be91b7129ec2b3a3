"""The block of faulty.yaml: it counts, or fails as its `mode` parameter says."""

from __future__ import annotations

import os
import time

from redcube.blocks import transition_block


@transition_block(reads={"n": "int"}, writes={"next": "int"}, params=("mode",))
def act(n: int, mode: str = "ok") -> dict[str, int]:
    """Count the steps; `raise`, `exit`, `sleep` and `slow` fail the run in their way."""
    if mode == "raise" and n >= 3:
        raise ValueError("asked to fail at the fourth step")
    if mode == "exit" and n >= 3:
        os._exit(3)
    if mode == "sleep":
        time.sleep(600)  # past every --job-timeout the tests give
    if mode == "slow":
        time.sleep(0.05)
    return {"next": n + 1}
