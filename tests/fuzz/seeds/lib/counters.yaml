# Templates another spec takes by name (from_file.yaml): a counting agent and its ticker.
templates:
  counter:
    meaning: an agent whose control subsystem counts to a limit, then stops
    params:
      sub: {type: name, meaning: the control subsystem's name}
      limit: {type: int, default: 5, meaning: where it stops}
      period: {type: int, default: 10, meaning: the time step in ms}
    agent:
      meaning: counts to ${limit}
      subsystems:
        ${sub}:
          kind: control
          period_ms: ${period}
          memory:
            n: {type: int, init: 0, meaning: the count}
          behaviours:
            Count:
              initial: n < ${limit}
              terminal: true
              transitions:
                - target: memory
                  blocks:
                    - call: redcube.agents.examples.counter:increment
                      in: {value: n}
                  set: {n: next}
            Stop:
              initial: n >= ${limit}
              terminal: true
