# expect: 15:14: error: image channel S1.frame has no shape: the scripted plant gives a black image of the declared shape | hint: declare it, e.g. shape: [480, 640, 3]
redcube: 1
name: u
plant: {model: scripted}
devices:
  L1:
    kind: real_effector
    period_ms: 100
    inputs:
      on: {type: bool}
  S1:
    kind: real_receptor
    period_ms: 100
    outputs:
      frame: {type: image}
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 100
        behaviours:
          Run: {initial: true, terminal: false}
