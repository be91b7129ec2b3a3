# A small spec that uses every part of the format once; it must validate cleanly.
redcube: 1
name: minimal
description: one agent with a control subsystem, a virtual effector and a virtual receptor
assumptions:
  speed_max: {value: 0.5, unit: m/s, meaning: the fastest the tip moves, travel_per_step: [e, c]}
devices:
  arm:
    kind: real_effector
    period_ms: 1
    inputs:
      u: {type: float, unit: m}
    outputs:
      q: {type: float, unit: m}
  cam:
    kind: real_receptor
    period_ms: 4
    outputs:
      img: {type: image, shape: [4, 4, 3]}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 2
        memory:
          mode: {type: enum, values: [FREE, BUSY], init: FREE}
          n: {type: int, init: {period_ratio: [c, e]}}
          goal: {type: float, unit: m, init: 0.25}
          home: {type: pose, init: {xyz: [0.1, 0.0, 0.2], rpy_deg: [180, 0, 0]}}
        inputs:
          seen: {from: r.out}
          pos: {from: e.out}
        outputs:
          cmd:
            to: e.cmd
            fields:
              u: {type: float, unit: m}
              n: {type: int}
        behaviours:
          Idle:
            initial: not new(seen) and mode == FREE
            terminal: true
            transitions:
              - target: cmd
                set: {u: {value: 0.0}, n: n}
          Reach:
            initial: new(seen) and mode == FREE
            terminal: mode == BUSY
            transitions:
              - target: cmd
                blocks:
                  - call: blocks:step_towards
                    in: {x: pos.q, target: seen.x}
                    params: {gain: 0.5}
                set: {u: u, n: n}
              - target: memory
                blocks:
                  - call: blocks:arrived
                    in: {x: pos.q, target: seen.x}
                set: {mode: mode}
          Back:
            initial: mode == BUSY
            terminal: mode == FREE or steps >= 100
            transitions:
              - target: cmd
                set: {u: goal, n: n}
              - target: memory
                when: steps >= 99
                set: {mode: {value: FREE}}
      e:
        kind: virtual_effector
        period_ms: 1
        inputs:
          cmd: {from: c.cmd}
          meas: {from: arm}
        outputs:
          out:
            to: c.pos
            fields:
              q: {type: float, unit: m}
          drive: {to: arm}
        behaviours:
          Follow:
            initial: true
            terminal: false
            transitions:
              - target: drive
                set: {u: cmd.u}
              - target: out
                set: {q: meas.q}
      r:
        kind: virtual_receptor
        period_ms: 4
        inputs:
          frame: {from: cam}
        outputs:
          out:
            to: c.seen
            fields:
              x: {type: float, unit: m}
        behaviours:
          Look:
            initial: true
            terminal: false
            transitions:
              - target: out
                when: found
                blocks:
                  - call: blocks:find
                    in: {image: frame.img}
                set: {x: x}
