# The traffic light of traffic_light.yaml with one mistake, for `redcube check` to find: the
# lamps' driver lights what it is told (Switch) but forgets to remember it, so between two
# commands (Hold) it relights what it remembers from the start, green. The pedestrians'
# green is the controller's red phase. The phases are ten times shorter than the real
# light's (green at least 0.5 s, amber 0.3 s), so that the counterexample is short to read.
redcube: 1
name: traffic_light_broken
description: >
  A traffic light that stays green for the traffic until a pedestrian presses the button,
  then runs amber, red (the pedestrians cross) and red-and-amber before green again.

assumptions:
  vehicle_speed_max:
    value: 13.9
    unit: m/s
    meaning: the speed limit of the road (50 km/h)
    travel_per_step: [controller]

# The world is not simulated: the scenario lists the button presses, the lamps are recorded.
plant:
  model: scripted
  scenario: scenarios/traffic_light.yaml

devices:
  B1:
    kind: real_receptor
    period_ms: 20
    symbol: B_1
    meaning: the pedestrians' push button
    outputs:
      pressed: {type: bool, symbol: p, meaning: the contact is closed}
  L1:
    kind: real_effector
    period_ms: 50
    symbol: L_1
    meaning: the lamp head facing the traffic
    inputs:
      red: {type: bool, symbol: "l_r", meaning: the red lamp is lit}
      amber: {type: bool, symbol: "l_a", meaning: the amber lamp is lit}
      green: {type: bool, symbol: "l_g", meaning: the green lamp is lit}

agents:
  crossing:
    meaning: the crossing's controller with its button and lamps
    subsystems:
      controller:
        kind: control
        symbol: c
        period_ms: 100
        period_reason: >
          phases last whole seconds, so a tenth of a second is fine enough; at the speed
          limit a car moves 1.39 m per step
        meaning: decides the phase of the light
        memory:
          phase:
            type: enum
            values: [GREEN, AMBER, RED, RED_AMBER]
            symbol: \varphi
            meaning: the phase the light shows
            init: GREEN
          elapsed: {type: int, symbol: n_e, meaning: steps spent in the phase, init: 0}
          green_min: {type: int, symbol: "n_{g,min}", meaning: shortest green for the traffic (steps), init: 5}
        inputs:
          x_b:
            from: button.y_c
            symbol: "{}^{c}x_{b}"
            meaning: a pedestrian's request, from the button
        outputs:
          y_l:
            to: lamps.x_c
            symbol: "{}^{c}y_{l}"
            meaning: the lamps to light
            fields:
              red: {type: bool, symbol: "l_r", meaning: light the red lamp}
              amber: {type: bool, symbol: "l_a", meaning: light the amber lamp}
              green: {type: bool, symbol: "l_g", meaning: light the green lamp}
        behaviours:
          Rest:
            meaning: green for the traffic; count how long it has lasted
            initial: phase == GREEN and not (new(x_b) and elapsed >= green_min)
            terminal: true
            transitions:
              - target: y_l
                set:
                  red: {value: false}
                  amber: {value: false}
                  green: {value: true}
              - target: memory
                blocks:
                  - call: redcube.agents.examples.traffic_light:count_up
                    label: count the green
                    in: {value: elapsed}
                set: {elapsed: next}
          Start:
            meaning: a request after the minimum green; begin the cycle with amber
            initial: phase == GREEN and new(x_b) and elapsed >= green_min
            terminal: true
            transitions:
              - target: memory
                blocks:
                  - call: redcube.agents.examples.traffic_light:start_cycle
                    label: first phase
                    in: {request: x_b.request}
                    out: {phase: first_phase}
                set: {phase: first_phase, elapsed: {value: 0}}
              - target: y_l
                blocks:
                  - call: redcube.agents.examples.traffic_light:lamp_pattern
                    label: lamps of the phase
                    in: {phase: first_phase}
                set: {red: red, amber: amber, green: green}
          Cycle:
            meaning: amber, red, red and amber, each for its duration, then green
            initial: phase != GREEN
            terminal: phase == GREEN
            transitions:
              - target: memory
                blocks:
                  - call: redcube.agents.examples.traffic_light:advance_phase
                    label: next phase
                    params: {amber_steps: 3, red_steps: 6, red_amber_steps: 1}
                set: {phase: next_phase, elapsed: next_elapsed}
              - target: y_l
                blocks:
                  - call: redcube.agents.examples.traffic_light:lamp_pattern
                    label: lamps of the phase
                    in: {phase: next_phase}
                set: {red: red, amber: amber, green: green}

      button:
        kind: virtual_receptor
        symbol: r
        period_ms: 20
        period_reason: a press lasts at least 100 ms, so every press is seen in five samples or more
        meaning: turns the sampled contact into one request per press
        memory:
          was_pressed: {type: bool, symbol: p_p, meaning: the contact at the previous sample, init: false}
        inputs:
          x_B:
            from: B1
            symbol: "{}^{r}x_{B}"
            meaning: the button's contact
        outputs:
          y_c:
            to: controller.x_b
            symbol: "{}^{r}y_{c}"
            meaning: a request, to the controller
            fields:
              request: {type: bool, symbol: r, meaning: a pedestrian asks to cross}
        behaviours:
          Sense:
            meaning: sample the contact at every step
            initial: true
            terminal: false
            transitions:
              - target: y_c
                when: request
                blocks:
                  - call: redcube.agents.examples.traffic_light:rising_edge
                    label: press begins
                    in: {pressed: x_B.pressed}
                set: {request: request}
              - target: memory
                set: {was_pressed: x_B.pressed}

      lamps:
        kind: virtual_effector
        symbol: e
        period_ms: 50
        period_reason: twice per controller step, so a new phase is lit within 50 ms
        meaning: drives the lamp head, safely
        memory:
          red_p: {type: bool, symbol: "l_{r,p}", meaning: red lamp as last lit, init: false}
          amber_p: {type: bool, symbol: "l_{a,p}", meaning: amber lamp as last lit, init: false}
          green_p: {type: bool, symbol: "l_{g,p}", meaning: green lamp as last lit, init: true}
        inputs:
          x_c:
            from: controller.y_l
            symbol: "{}^{e}x_{c}"
            meaning: the lamps to light, from the controller
        outputs:
          y_L:
            to: L1
            symbol: "{}^{e}y_{L}"
            meaning: the lamps lit
        behaviours:
          Hold:
            meaning: no new command; keep the lamps as they are
            initial: not new(x_c)
            terminal: true
            transitions:
              - target: y_L
                blocks:
                  - call: redcube.agents.examples.traffic_light:interlock
                    label: safe lamps
                    extension: a lamp driver must never show green with red or amber, nor go dark
                    in: {red: red_p, amber: amber_p, green: green_p}
                set: {red: red_on, amber: amber_on, green: green_on}
          Switch:
            meaning: light the commanded lamps
            initial: new(x_c)
            terminal: true
            transitions:
              - target: y_L
                blocks:
                  - call: redcube.agents.examples.traffic_light:interlock
                    label: safe lamps
                    extension: a lamp driver must never show green with red or amber, nor go dark
                    in: {red: x_c.red, amber: x_c.amber, green: x_c.green}
                set: {red: red_on, amber: amber_on, green: green_on}

# Safety properties, decided by `redcube check` (docs/properties.md). The pedestrians have
# no lamp of their own in this spec: they cross during the controller's red phase.
properties:
  no_green_while_crossing:
    never: L1.green and controller.phase == RED
    meaning: the traffic never sees green while the pedestrians cross
  lamps_never_conflict:
    never: L1.green and (L1.red or L1.amber)
    meaning: the lamp head never shows green together with red or amber
