# expect: 4:14: error: recursive alias: this node contains an alias to itself
redcube: 1
name: tiny
description: &d [text, *d]
agents: {}
