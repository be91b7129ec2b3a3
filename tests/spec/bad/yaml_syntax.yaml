# expect: 4:7: error: YAML syntax: expected ',' or ']', but got ':' | hint: while parsing a flow sequence, which starts at line 3, column 7
redcube: 1
name: [tiny
agents: {}
