# A controller whose one block fails the way its `mode` parameter says, for the campaign
# tests: ok, raise (a ValueError at the fourth step), exit (the process ends, as a crash
# would), sleep (it hangs), slow (each step takes 50 ms of wall time).
redcube: 1
name: faulty
description: A controller that fails on purpose, the way a campaign must survive.

agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 100
        period_reason: ten steps a second, so one second of run is ten calls of the block
        memory:
          n: {type: int, init: 0, meaning: steps made}
        behaviours:
          Act:
            meaning: call the block once per step
            initial: true
            terminal: true
            transitions:
              - target: memory
                blocks:
                  - call: faulty_blocks:act
                    label: act
                    in: {n: n}
                    params: {mode: ok}
                set: {n: next}
