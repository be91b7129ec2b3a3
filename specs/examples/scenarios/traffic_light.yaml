# Pedestrians at the crossing of specs/examples/traffic_light.yaml, for the scripted plant:
# the push button B1 is held for 0.2 s at each press; the lamp head L1 is recorded.
#
# The controller keeps a request until it can serve it: green lasts at least 5 s (green_min,
# 50 steps of 100 ms), then amber 3 s, red 6 s, red and amber 1 s. So:
# - 1 s: too early, within the minimum green; amber at 5 s, red at 8 s, green again at 15 s;
# - 22 s: a normal press, the green having lasted its minimum; amber at once, red at 25 s;
# - 24 s: during that cycle (amber); red comes at 25 s with the cycle, and the request,
#   kept, runs one more cycle after the next minimum green (amber 37 s, green 47 s);
# - 54 s: a later press on a long green; amber at once, red at 57 s.
seed: 0
duration_s: 60
devices:
  B1:
    pressed:
      initial: false
      steps:
        - {t: 1.0, value: true}
        - {t: 1.2, value: false}
        - {t: 22.0, value: true}
        - {t: 22.2, value: false}
        - {t: 24.0, value: true}
        - {t: 24.2, value: false}
        - {t: 54.0, value: true}
        - {t: 54.2, value: false}
