# expect: 1:1: error: a spec is a mapping of keys, not a list
- redcube: 1
- name: tiny
