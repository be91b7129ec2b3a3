# expect: 3:7: error: Python object tag '!!python/object/apply:os.system' is refused | hint: a spec is plain data
redcube: 1
name: !!python/object/apply:os.system ['echo owned']
agents: {}
