# Two agents, each with a control subsystem `c`, handing a counter back and forth through
# inter-agent buffers: a1.c sends its count to a2.c, which sends back the count plus one.
# Agent a1 also has a virtual receptor that ticks, to show an agent's private subsystem
# beside its inter-agent link, and agent a2 a virtual effector that drives a device, which
# belongs to a2 alone (the spec names no plant: the devices run on the scripted plant).
redcube: 1
name: two_counters
description: Two control subsystems of different agents exchanging a counter.

agents:
  a1:
    meaning: the agent that starts the count
    subsystems:
      c:
        kind: control
        period_ms: 20
        memory:
          count: {type: int, init: 0, meaning: the last count received}
          ratio: {type: int, init: {period_ratio: [c, ticker]}}
        inputs:
          x_ticks: {from: ticker.y_c}
          in_x: {from: a2.c.out_x, meaning: the count a2 sends back}
        outputs:
          out_x:
            to: a2.c.in_x
            meaning: the count a1 sends
            fields:
              n: {type: int, meaning: a count}
        behaviours:
          Send:
            initial: not new(in_x)
            terminal: true
            transitions:
              - target: out_x
                set: {n: count}
          Take:
            initial: new(in_x)
            terminal: true
            transitions:
              - target: memory
                set: {count: in_x.n}
      ticker:
        kind: virtual_receptor
        period_ms: 10
        memory:
          ticks: {type: int, init: 0}
        outputs:
          y_c:
            to: c.x_ticks
            fields:
              ticks: {type: int}
        behaviours:
          Tick:
            initial: true
            terminal: false
            transitions:
              - target: y_c
                blocks:
                  - call: redcube.agents.examples.counter:increment
                    in: {value: ticks}
                set: {ticks: next}
              - target: memory
                set: {ticks: next}
  a2:
    meaning: the agent that counts on
    subsystems:
      c:
        kind: control
        period_ms: 40
        memory:
          seen: {type: int, init: 0}
          slower: {type: int, init: {period_ratio: [c, a1.c]}}
        inputs:
          in_x: {from: a1.c.out_x}
        outputs:
          out_x:
            to: a1.c.in_x
            fields:
              n: {type: int}
          shown:
            to: show.shown
            fields:
              n: {type: int}
        behaviours:
          Idle:
            initial: not new(in_x)
            terminal: true
          Answer:
            initial: new(in_x)
            terminal: true
            transitions:
              - target: memory
                set: {seen: in_x.n}
              - target: out_x
                blocks:
                  - call: redcube.agents.examples.counter:increment
                    in: {value: in_x.n}
                set: {n: next}
              - target: shown
                set: {n: in_x.n}
      show:
        kind: virtual_effector
        period_ms: 40
        inputs:
          shown: {from: c.shown}
        outputs:
          lamp_cmd:
            to: lamp
        behaviours:
          Idle:
            initial: not new(shown)
            terminal: true
          Show:
            initial: new(shown)
            terminal: true
            transitions:
              - target: lamp_cmd
                set: {level: shown.n}
devices:
  lamp:
    kind: real_effector
    period_ms: 40
    meaning: a lamp that shows a2's last count
    inputs:
      level: {type: int}
assumptions:
  speed:
    value: 0.5
    unit: m/s
    travel_per_step: [a1.ticker]
