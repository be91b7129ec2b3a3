# expect: 35:22: error: initial conditions of Wait and Rest in c are not mutually exclusive: both hold when b0 = false, b1 = false, b2 = false, b3 = true
# expect: 32:23: warning: behaviour Wait of c can never end
# Sixteen boolean atoms: the enumeration that decided this took hours; the solver, a moment.
redcube: 1
name: sixteen
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          b0: {type: bool}
          b1: {type: bool}
          b2: {type: bool}
          b3: {type: bool}
          b4: {type: bool}
          b5: {type: bool}
          b6: {type: bool}
          b7: {type: bool}
          b8: {type: bool}
          b9: {type: bool}
          b10: {type: bool}
          b11: {type: bool}
          b12: {type: bool}
          b13: {type: bool}
          b14: {type: bool}
          b15: {type: bool}
        behaviours:
          Wait:
            initial: b0 or b1 or b2 or b3
            terminal: b4 and b5 and b6 and b7 and b8 and b9 and b10 and b11 and b12 and b13 and b14 and b15
            transitions: [{target: memory, set: {b4: {value: false}, b5: {value: false}, b6: {value: false}, b7: {value: false}, b8: {value: false}, b9: {value: false}, b10: {value: false}, b11: {value: false}, b12: {value: false}, b13: {value: false}, b14: {value: false}, b15: {value: false}}}]
          Rest:
            initial: not b0 and not b1
            terminal: true
            transitions: [{target: memory, set: {b0: {value: true}, b1: {value: true}, b2: {value: false}, b3: {value: false}}}]
