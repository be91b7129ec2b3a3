# expect: 5:1: error: YAML syntax: found character '\t' that cannot start any token | hint: YAML indentation must use spaces, not tabs
redcube: 1
name: tiny
agents:
	a: {}
