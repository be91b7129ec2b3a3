# expect: 3:7: error: unsupported YAML tag '!secret'
redcube: 1
name: !secret tiny
agents: {}
