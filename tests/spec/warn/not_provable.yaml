# expect: 30:22: warning: not provable: whether behaviour Crowded of c is reachable: the time limit (3 s) ran out | hint: --proof-timeout
# Eleven pigeons in ten holes, as integers: whether Crowded can ever be selected is a hard
# question for any solver, and the time limit (3 s per subsystem by default) runs out.
redcube: 1
name: pigeons
agents:
  a:
    subsystems:
      c:
        kind: control
        period_ms: 10
        memory:
          h0: {type: int}
          h1: {type: int}
          h2: {type: int}
          h3: {type: int}
          h4: {type: int}
          h5: {type: int}
          h6: {type: int}
          h7: {type: int}
          h8: {type: int}
          h9: {type: int}
          h10: {type: int}
        behaviours:
          Spread:
            initial: not (0 <= h0 <= 9 and 0 <= h1 <= 9 and 0 <= h2 <= 9 and 0 <= h3 <= 9 and 0 <= h4 <= 9 and 0 <= h5 <= 9 and 0 <= h6 <= 9 and 0 <= h7 <= 9 and 0 <= h8 <= 9 and 0 <= h9 <= 9 and 0 <= h10 <= 9 and h0 != h1 and h0 != h2 and h0 != h3 and h0 != h4 and h0 != h5 and h0 != h6 and h0 != h7 and h0 != h8 and h0 != h9 and h0 != h10 and h1 != h2 and h1 != h3 and h1 != h4 and h1 != h5 and h1 != h6 and h1 != h7 and h1 != h8 and h1 != h9 and h1 != h10 and h2 != h3 and h2 != h4 and h2 != h5 and h2 != h6 and h2 != h7 and h2 != h8 and h2 != h9 and h2 != h10 and h3 != h4 and h3 != h5 and h3 != h6 and h3 != h7 and h3 != h8 and h3 != h9 and h3 != h10 and h4 != h5 and h4 != h6 and h4 != h7 and h4 != h8 and h4 != h9 and h4 != h10 and h5 != h6 and h5 != h7 and h5 != h8 and h5 != h9 and h5 != h10 and h6 != h7 and h6 != h8 and h6 != h9 and h6 != h10 and h7 != h8 and h7 != h9 and h7 != h10 and h8 != h9 and h8 != h10 and h9 != h10)
            terminal: true
            transitions: [{target: memory, set: {h0: {value: 0}, h1: {value: 0}, h2: {value: 0}, h3: {value: 0}, h4: {value: 0}, h5: {value: 0}, h6: {value: 0}, h7: {value: 0}, h8: {value: 0}, h9: {value: 0}, h10: {value: 0}}}]
          Crowded:
            initial: 0 <= h0 <= 9 and 0 <= h1 <= 9 and 0 <= h2 <= 9 and 0 <= h3 <= 9 and 0 <= h4 <= 9 and 0 <= h5 <= 9 and 0 <= h6 <= 9 and 0 <= h7 <= 9 and 0 <= h8 <= 9 and 0 <= h9 <= 9 and 0 <= h10 <= 9 and h0 != h1 and h0 != h2 and h0 != h3 and h0 != h4 and h0 != h5 and h0 != h6 and h0 != h7 and h0 != h8 and h0 != h9 and h0 != h10 and h1 != h2 and h1 != h3 and h1 != h4 and h1 != h5 and h1 != h6 and h1 != h7 and h1 != h8 and h1 != h9 and h1 != h10 and h2 != h3 and h2 != h4 and h2 != h5 and h2 != h6 and h2 != h7 and h2 != h8 and h2 != h9 and h2 != h10 and h3 != h4 and h3 != h5 and h3 != h6 and h3 != h7 and h3 != h8 and h3 != h9 and h3 != h10 and h4 != h5 and h4 != h6 and h4 != h7 and h4 != h8 and h4 != h9 and h4 != h10 and h5 != h6 and h5 != h7 and h5 != h8 and h5 != h9 and h5 != h10 and h6 != h7 and h6 != h8 and h6 != h9 and h6 != h10 and h7 != h8 and h7 != h9 and h7 != h10 and h8 != h9 and h8 != h10 and h9 != h10
            terminal: true
