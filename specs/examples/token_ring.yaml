# Two agents hand a token back and forth: a system of several agents, without a plant.
#
# Each agent has one control subsystem, both named `c` (a run names them a1.c and a2.c).
# They talk through inter-agent buffers: a1.c's output y_t is a2.c's input x_t and the
# other way round, a cycle between the agents. The holder keeps the token for `hold`
# steps, then passes it on with its count of hand-overs raised by one; the other takes it
# at its first step after the hand-over. a1.c steps every 20 ms, a2.c every 30 ms.
redcube: 1
name: token_ring
description: Two agents passing a token to each other through inter-agent buffers.

agents:
  a1:
    meaning: holds the token first
    subsystems:
      c:
        kind: control
        period_ms: 20
        period_reason: any rate works; a2 is slower, to show agents at different time steps
        memory:
          has: {type: bool, init: true, meaning: whether this agent holds the token}
          token: {type: int, init: 0, meaning: the hand-overs counted on the token}
          hold: {type: int, init: 3, meaning: steps the token is kept before it is passed}
        inputs:
          x_t: {from: a2.c.y_t, meaning: the token from a2}
        outputs:
          y_t:
            to: a2.c.x_t
            meaning: the token to a2
            fields:
              token: {type: int, meaning: the hand-overs so far (this one included)}
        behaviours:
          Hold:
            meaning: keep the token for hold steps, then pass it on
            initial: has
            terminal: steps >= hold
            transitions:
              - target: y_t
                when: steps >= hold
                blocks:
                  - call: redcube.agents.examples.counter:increment
                    in: {value: token}
                set: {token: next}
              - target: memory
                when: steps >= hold
                set: {has: {value: false}, token: next}
          Wait:
            meaning: the other agent has the token
            initial: not has and not new(x_t)
            terminal: true
          Take:
            meaning: the token has arrived
            initial: not has and new(x_t)
            terminal: true
            transitions:
              - target: memory
                set: {has: {value: true}, token: x_t.token}
  a2:
    meaning: waits for the token first
    subsystems:
      c:
        kind: control
        period_ms: 30
        memory:
          has: {type: bool, init: false, meaning: whether this agent holds the token}
          token: {type: int, init: 0, meaning: the hand-overs counted on the token}
          hold: {type: int, init: 2, meaning: steps the token is kept before it is passed}
        inputs:
          x_t: {from: a1.c.y_t, meaning: the token from a1}
        outputs:
          y_t:
            to: a1.c.x_t
            meaning: the token to a1
            fields:
              token: {type: int, meaning: the hand-overs so far (this one included)}
        behaviours:
          Hold:
            meaning: keep the token for hold steps, then pass it on
            initial: has
            terminal: steps >= hold
            transitions:
              - target: y_t
                when: steps >= hold
                blocks:
                  - call: redcube.agents.examples.counter:increment
                    in: {value: token}
                set: {token: next}
              - target: memory
                when: steps >= hold
                set: {has: {value: false}, token: next}
          Wait:
            meaning: the other agent has the token
            initial: not has and not new(x_t)
            terminal: true
          Take:
            meaning: the token has arrived
            initial: not has and new(x_t)
            terminal: true
            transitions:
              - target: memory
                set: {has: {value: true}, token: x_t.token}

# `redcube check` proves these for every run; a property names a subsystem with its agent.
properties:
  one_holder:
    never: a1.c.has and a2.c.has
    meaning: the token is held by one agent at a time
  nothing_pending_while_holding:
    never: (a1.c.has and new(a1.c.x_t)) or (a2.c.has and new(a2.c.x_t))
    meaning: no second token arrives while an agent holds one
