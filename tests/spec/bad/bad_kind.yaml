# expect: 8:15: error: kind: Input should be 'control', 'virtual_effector' or 'virtual_receptor'
redcube: 1
name: tiny
agents:
  a:
    subsystems:
      c:
        kind: controller
        period_ms: 10
        behaviours:
          Run: {initial: true, terminal: false}
