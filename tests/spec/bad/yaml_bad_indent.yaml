# expect: 4:9: error: YAML syntax: mapping values are not allowed here
redcube: 1
name: tiny
  agents: {}
