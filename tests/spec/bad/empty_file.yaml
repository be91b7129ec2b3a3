# expect: 1:1: error: spec file is empty
