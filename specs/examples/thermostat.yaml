# A room kept warm by a thermostat: the example of a plant written by its user.
#
# One agent `thermostat`: the virtual receptor `thermo` (1 s) smooths the readings of the
# thermometer T1; the control subsystem `c` (2 s) turns the heating on below 20.5 degC and
# off above 21.5 degC; the virtual effector `heater` (1 s) sets the power of the heater H1.
# The plant is the class Room of room.py, beside this file: a first-order thermal model of
# the room (docs/plants.md tells how such a plant is written).
redcube: 1
name: thermostat
description: >
  A thermostat with hysteresis keeps a room between 20.5 and 21.5 degC with a 2 kW electric
  heater, on a cold day: the room starts at 15 degC, outside it is 5 degC.

plant:
  model: room:Room
  params:
    initial_degc: 15.0
    outside_degc: 5.0
    tau_s: 900.0
    capacity_j_per_k: 72000.0
    heater_max_w: 2000.0
    noise_degc: 0.05
    band_degc: [20.5, 21.5]
    duration_s: 2400.0

assumptions:
  warming_rate_max:
    value: 0.028
    unit: degC/s
    meaning: >
      the fastest the room warms: the heater at full power and the room at the outside
      temperature, (5 - 5) / 900 + 2000 / 72000
    travel_per_step: [c, thermo]
  cooling_rate_max:
    value: 0.018
    unit: degC/s
    meaning: the fastest the room cools inside the band, (5 - 21.5) / 900
    travel_per_step: [c, thermo]

devices:
  T1:
    kind: real_receptor
    period_ms: 1000
    symbol: T_1
    meaning: the room's thermometer
    outputs:
      temp: {type: float, unit: degC, symbol: T, meaning: the air temperature it reads}
  H1:
    kind: real_effector
    period_ms: 1000
    symbol: H_1
    meaning: the electric heater
    inputs:
      power: {type: float, unit: W, symbol: P, meaning: the electric power it turns into heat}

agents:
  thermostat:
    meaning: keeps the room in its comfort band
    subsystems:
      c:
        kind: control
        symbol: c
        period_ms: 2000
        period_reason: >
          the room changes by at most 0.056 degC in 2 s, a twentieth of the 1 degC between
          the thresholds, so deciding every 2 s overshoots them by little
        meaning: decides whether the room needs heating, with a gap between on and off
        memory:
          mode:
            type: enum
            values: [IDLE, HEATING]
            symbol: \mu
            meaning: whether the heater is wanted
            init: IDLE
          on_below: {type: float, unit: degC, symbol: "T_{on}", meaning: heat below this, init: 20.5}
          off_above: {type: float, unit: degC, symbol: "T_{off}", meaning: stop above this, init: 21.5}
        inputs:
          x_t:
            from: thermo.y_c
            symbol: "{}^{c}x_{t}"
            meaning: the room's smoothed temperature, from the thermometer's receptor
        outputs:
          y_h:
            to: heater.x_c
            symbol: "{}^{c}y_{h}"
            meaning: whether to heat, to the heater's effector
            fields:
              heat: {type: bool, symbol: h, meaning: the heater is to be on}
        behaviours:
          Wait:
            meaning: no new temperature yet
            initial: not new(x_t)
            terminal: true
          Idle:
            meaning: warm enough; the heater stays off
            initial: new(x_t) and mode == IDLE and x_t.temp >= on_below
            terminal: true
            transitions:
              - target: y_h
                set: {heat: {value: false}}
          StartHeating:
            meaning: the room fell below the lower threshold; turn the heater on
            initial: new(x_t) and mode == IDLE and x_t.temp < on_below
            terminal: true
            transitions:
              - target: y_h
                set: {heat: {value: true}}
              - target: memory
                set: {mode: {value: HEATING}}
          Heat:
            meaning: not yet warm enough; the heater stays on
            initial: new(x_t) and mode == HEATING and x_t.temp <= off_above
            terminal: true
            transitions:
              - target: y_h
                set: {heat: {value: true}}
          StopHeating:
            meaning: the room rose above the upper threshold; turn the heater off
            initial: new(x_t) and mode == HEATING and x_t.temp > off_above
            terminal: true
            transitions:
              - target: y_h
                set: {heat: {value: false}}
              - target: memory
                set: {mode: {value: IDLE}}

      thermo:
        kind: virtual_receptor
        symbol: r
        period_ms: 1000
        period_reason: one step per reading of the thermometer, which gives one a second
        meaning: smooths the thermometer's readings
        memory:
          t_f: {type: float, unit: degC, symbol: "\\hat{T}", meaning: the smoothed temperature, init: 0.0}
          primed: {type: bool, symbol: p, meaning: a first reading was taken, init: false}
        inputs:
          x_T:
            from: T1
            symbol: "{}^{r}x_{T}"
            meaning: the thermometer's reading
        outputs:
          y_c:
            to: c.x_t
            symbol: "{}^{r}y_{c}"
            meaning: the smoothed temperature, to the controller
            fields:
              temp: {type: float, unit: degC, symbol: "\\hat{T}", meaning: the smoothed temperature}
        behaviours:
          Prime:
            meaning: the first reading starts the average
            initial: not primed
            terminal: true
            transitions:
              - target: y_c
                set: {temp: x_T.temp}
              - target: memory
                set: {t_f: x_T.temp, primed: {value: true}}
          Smooth:
            meaning: every later reading moves the average by half its difference
            initial: primed
            terminal: true
            transitions:
              - target: y_c
                blocks:
                  - call: thermostat_blocks:smooth
                    label: moving average
                    in: {reading: x_T.temp, previous: t_f}
                    params: {alpha: 0.5}
                set: {temp: smoothed}
              - target: memory
                set: {t_f: smoothed}

      heater:
        kind: virtual_effector
        symbol: e
        period_ms: 1000
        period_reason: twice per controller step, so a decision reaches the heater within 1 s
        meaning: turns the controller's decision into the heater's power
        memory:
          p_rated: {type: float, unit: W, symbol: "P_r", meaning: the heater's rated power, init: 2000.0}
          on: {type: bool, symbol: "h_p", meaning: the heater as last commanded, init: false}
        inputs:
          x_c:
            from: c.y_h
            symbol: "{}^{e}x_{c}"
            meaning: whether to heat, from the controller
        outputs:
          y_H:
            to: H1
            symbol: "{}^{e}y_{H}"
            meaning: the heater's power
        behaviours:
          Hold:
            meaning: no new decision; the heater keeps its power
            initial: not new(x_c)
            terminal: true
          On:
            meaning: heat at the rated power
            initial: new(x_c) and x_c.heat
            terminal: true
            transitions:
              - target: y_H
                set: {power: p_rated}
              - target: memory
                set: {on: x_c.heat}
          Off:
            meaning: no heat
            initial: new(x_c) and not x_c.heat
            terminal: true
            transitions:
              - target: y_H
                set: {power: {value: 0.0}}
              - target: memory
                set: {on: x_c.heat}
