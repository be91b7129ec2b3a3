"""The one transition block of `thermostat.yaml`: smoothing the thermometer's readings."""

from __future__ import annotations

from redcube.blocks import transition_block


@transition_block(
    reads={"reading": "float", "previous": "float"},
    writes={"smoothed": "float"},
    params=("alpha",),
    latex=r"\hat{T}_k = \alpha T_k + (1 - \alpha) \hat{T}_{k-1}",
)
def smooth(reading: float, previous: float, alpha: float = 0.5) -> dict[str, float]:
    """An exponential moving average: the new reading weighs `alpha`, the past the rest.

    It keeps the thermometer's noise from reaching the thermostat's thresholds at the cost
    of a lag of about (1 - alpha) / alpha samples.
    """
    return {"smoothed": alpha * reading + (1.0 - alpha) * previous}
