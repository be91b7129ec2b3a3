"""Blocks of specs/examples/traffic_light.yaml: a pedestrian-crossing traffic light.

The control subsystem keeps the traffic green until a pedestrian's request has been seen
and the green has lasted its minimum, then runs amber → red → red-and-amber → green, each
phase for a whole number of its steps. The button's virtual receptor turns the sampled
contact into requests (one per press); the lamps' virtual effector drives the lamps and
never lights green together with red or amber.
"""

from __future__ import annotations

from redcube.blocks import transition_block

PHASES = ("GREEN", "AMBER", "RED", "RED_AMBER")
_NEXT = {"AMBER": "RED", "RED": "RED_AMBER", "RED_AMBER": "GREEN"}
_LAMPS = {
    "GREEN": (False, False, True),
    "AMBER": (False, True, False),
    "RED": (True, False, False),
    "RED_AMBER": (True, True, False),
}


@transition_block(
    reads={"pressed": "bool", "was_pressed": "bool"},
    writes={"request": "bool"},
    ensures="request == (pressed and not was_pressed)",
    latex=r"r = p \land \neg p_p",
)
def rising_edge(pressed: bool, was_pressed: bool) -> dict[str, bool]:
    """A request once per press: the contact is closed now and was open at the last sample."""
    return {"request": bool(pressed and not was_pressed)}


@transition_block(
    reads={"value": "int"},
    writes={"next": "int"},
    params=("ceiling",),
    ensures=(
        "value + 1 <= ceiling and next == value + 1 or value + 1 > ceiling and next == ceiling"
    ),
    latex=r"n' = \min(n + 1, n_{max})",
)
def count_up(value: int, ceiling: int = 10_000) -> dict[str, int]:
    """One more step, held at `ceiling` so that a long green does not count without bound."""
    return {"next": min(value + 1, ceiling)}


@transition_block(
    reads={"request": "bool"},
    writes={"phase": "enum"},
    ensures="request and phase == AMBER or not request and phase == GREEN",
    latex=(r"\varphi' = \begin{cases} \mathrm{AMBER} & r \\ \mathrm{GREEN} & "
           r"\text{otherwise}\end{cases}"),
)
def start_cycle(request: bool) -> dict[str, str]:
    """The first phase of a crossing cycle: amber when the button's message is a request."""
    return {"phase": "AMBER" if request else "GREEN"}


@transition_block(
    reads={"phase": "enum", "elapsed": "int"},
    writes={"next_phase": "enum", "next_elapsed": "int"},
    params=("amber_steps", "red_steps", "red_amber_steps"),
    ensures=(
        "phase == GREEN and next_phase == AMBER and next_elapsed == 0"
        " or phase == AMBER and elapsed + 1 >= amber_steps and next_phase == RED"
        " and next_elapsed == 0"
        " or phase == AMBER and elapsed + 1 < amber_steps and next_phase == AMBER"
        " and next_elapsed == elapsed + 1"
        " or phase == RED and elapsed + 1 >= red_steps and next_phase == RED_AMBER"
        " and next_elapsed == 0"
        " or phase == RED and elapsed + 1 < red_steps and next_phase == RED"
        " and next_elapsed == elapsed + 1"
        " or phase == RED_AMBER and elapsed + 1 >= red_amber_steps and next_phase == GREEN"
        " and next_elapsed == 0"
        " or phase == RED_AMBER and elapsed + 1 < red_amber_steps and next_phase == RED_AMBER"
        " and next_elapsed == elapsed + 1"
    ),
    latex=(r"(\varphi', n_e') = \begin{cases} (\mathrm{succ}(\varphi), 0) & n_e + 1 \geq "
           r"N(\varphi) \\ (\varphi, n_e + 1) & \text{otherwise}\end{cases}"),
)
def advance_phase(
    phase: str, elapsed: int, amber_steps: int = 30, red_steps: int = 60, red_amber_steps: int = 10
) -> dict[str, str | int]:
    """One step of the cycle: stay in the phase until its duration is over, then move on.

    `elapsed` counts the steps already spent in `phase`. A call in GREEN (outside a cycle)
    starts one, so the function is total over the phases.
    """
    if phase not in _NEXT:
        return {"next_phase": "AMBER", "next_elapsed": 0}
    duration = {"AMBER": amber_steps, "RED": red_steps, "RED_AMBER": red_amber_steps}[phase]
    if elapsed + 1 >= duration:
        return {"next_phase": _NEXT[phase], "next_elapsed": 0}
    return {"next_phase": phase, "next_elapsed": elapsed + 1}


@transition_block(
    reads={"phase": "enum"},
    writes={"red": "bool", "amber": "bool", "green": "bool"},
    ensures=(
        "red == (phase == RED or phase == RED_AMBER)"
        " and amber == (phase == AMBER or phase == RED_AMBER) and green == (phase == GREEN)"
    ),
    latex=r"(l_r, l_a, l_g) = L(\varphi)",
)
def lamp_pattern(phase: str) -> dict[str, bool]:
    """Which lamps a phase lights; an unknown phase lights red, the safe state."""
    red, amber, green = _LAMPS.get(phase, (True, False, False))
    return {"red": red, "amber": amber, "green": green}


@transition_block(
    reads={"red": "bool", "amber": "bool", "green": "bool"},
    writes={"red_on": "bool", "amber_on": "bool", "green_on": "bool"},
    ensures=(
        "(green and (red or amber) or not (red or amber or green))"
        " and red_on and not amber_on and not green_on"
        " or not (green and (red or amber) or not (red or amber or green))"
        " and red_on == red and amber_on == amber and green_on == green"
    ),
    latex=(r"(l_r', l_a', l_g') = \begin{cases} (1, 0, 0) & l_g \land (l_r \lor l_a) \lor "
           r"\neg(l_r \lor l_a \lor l_g) \\ (l_r, l_a, l_g) & \text{otherwise}\end{cases}"),
)
def interlock(red: bool, amber: bool, green: bool) -> dict[str, bool]:
    """The lamps to light: the command, unless it shows green with red or amber, or nothing.

    Both would mislead the traffic, so they fall back to red alone, the safe state.
    """
    if (green and (red or amber)) or not (red or amber or green):
        return {"red_on": True, "amber_on": False, "green_on": False}
    return {"red_on": bool(red), "amber_on": bool(amber), "green_on": bool(green)}
