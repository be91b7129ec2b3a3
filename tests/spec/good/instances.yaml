# Two agents written once: `relay` is an agent template, instantiated as a1 and a2, each
# naming the other as its peer; each has a ticker, an instance of the subsystem template
# `ticker`, and a lamp of its own (a device each instance declares).
redcube: 1
name: relays
description: Two instances of one agent template handing a count back and forth.

templates:
  ticker:
    meaning: a virtual receptor that counts its steps
    params:
      to: {type: text, meaning: the input buffer the count goes to}
      period: {type: int, default: 10, meaning: its time step in ms}
    subsystem:
      kind: virtual_receptor
      period_ms: ${period}
      memory:
        ticks: {type: int, init: 0}
      outputs:
        y_c:
          to: ${to}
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
  relay:
    meaning: an agent that takes a count from its peer and sends it back
    params:
      peer: {type: name, meaning: the other agent}
      lamp: {type: name, meaning: the name of its lamp device}
      period: {type: int, default: 20, meaning: the control subsystem's time step in ms}
      start: {default: 0, type: int, meaning: the count it starts with}
    devices:
      ${lamp}:
        kind: real_effector
        period_ms: ${period}
        meaning: the lamp of ${peer}'s partner
        inputs:
          on: {type: bool}
    agent:
      meaning: hands the count to ${peer}
      subsystems:
        c:
          kind: control
          period_ms: ${period}
          memory:
            count: {type: int, init: "${start}", meaning: the last count received}
          inputs:
            x_ticks: {from: ticker.y_c}
            in_x: {from: "${peer}.c.out_x", meaning: "the count ${peer} sends"}
          outputs:
            out_x:
              to: ${peer}.c.in_x
              fields:
                n: {type: int, meaning: a count}
            y_e:
              to: e.x_c
              fields:
                on: {type: bool, meaning: light the lamp}
          behaviours:
            Send:
              initial: not new(in_x)
              terminal: true
              transitions:
                - target: out_x
                  set: {n: count}
                - target: y_e
                  set: {on: {value: false}}
            Take:
              initial: new(in_x)
              terminal: true
              transitions:
                - target: memory
                  set: {count: in_x.n}
                - target: y_e
                  set: {on: {value: true}}
        e:
          kind: virtual_effector
          period_ms: ${period}
          inputs:
            x_c: {from: c.y_e}
          outputs:
            y_E: {to: "${lamp}"}
          behaviours:
            Pass:
              initial: true
              terminal: true
              transitions:
                - target: y_E
                  set: {on: x_c.on}
        ticker: {instance_of: ticker, with: {to: c.x_ticks}}

agents:
  a1:
    instance_of: relay
    with: {peer: a2, lamp: L1}
  a2:
    instance_of: relay
    meaning: the second relay, slower
    with: {peer: a1, lamp: L2, period: 40, start: 100}
    patch:
      subsystems:
        c: {meaning: the slower relay's control}
