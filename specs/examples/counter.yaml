# A first spec to read: two subsystems at different rates, no plant.
#
# The virtual receptor `ticker` counts its own steps every 30 ms and sends the count; the
# control subsystem `c` reads it every 100 ms, and once the count reaches `limit` holds for
# five steps before counting on.
redcube: 1
name: counter
description: A fast ticker and a slower controller, to show rates, buffers and new().

agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 100
        period_reason: slow enough to see several ticks per step
        memory:
          seen: {type: int, init: 0, meaning: the last count read}
          limit: {type: int, init: 20, meaning: the count at which to hold}
          phase: {type: enum, values: [COUNTING, HOLD], init: COUNTING}
        inputs:
          x_t: {from: ticker.y_c, meaning: the ticker's count}
        behaviours:
          Wait:
            meaning: nothing new from the ticker
            initial: not new(x_t) and phase == COUNTING
            terminal: true
          Read:
            meaning: take the new count and decide whether to hold
            initial: new(x_t) and phase == COUNTING
            terminal: true
            transitions:
              - target: memory
                blocks:
                  - call: redcube.agents.examples.counter:at_least
                    in: {value: x_t.count}
                  - call: redcube.agents.examples.counter:choose
                    in: {flag: reached}
                    params: {if_true: HOLD, if_false: COUNTING}
                set: {seen: x_t.count, phase: choice}
          Hold:
            meaning: hold for five steps, then count on with a higher limit
            initial: phase == HOLD
            terminal: phase == COUNTING
            transitions:
              - target: memory
                when: steps >= 5
                blocks:
                  - call: redcube.agents.examples.counter:increment
                    in: {value: limit}
                set: {phase: {value: COUNTING}, limit: next}
      ticker:
        kind: virtual_receptor
        period_ms: 30
        memory:
          count: {type: int, init: 0}
        outputs:
          y_c:
            to: c.x_t
            fields:
              count: {type: int, meaning: steps made so far}
        behaviours:
          Tick:
            initial: true
            terminal: false
            transitions:
              - target: y_c
                blocks:
                  - call: redcube.agents.examples.counter:increment
                    in: {value: count}
                set: {count: next}
              - target: memory
                set: {count: next}
