# expect: 9:9: error: merge keys ('<<') are not supported
redcube: 1
name: tiny
base: &b {kind: control}
agents:
  a:
    subsystems:
      c:
        <<: *b
