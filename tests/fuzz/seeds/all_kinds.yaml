# Every timeline kind of the scripted plant, for the devices of fuzz_harness.SCRIPTED_DEVICES:
# a seed the fuzzer mutates (it is valid as it stands).
seed: 3
duration_s: 20
devices:
  S1:
    temp: {csv: {file: levels.csv, time: t, column: level, interpolate: linear}}
    count: {random: {min: 0, max: 10, every_s: 0.5}}
    ok: {pulse: {period_s: 2, width_s: 0.5, start_s: 1.0, high: true, low: false}}
    mode: {random: {values: [IDLE, BUSY], every_s: 1.0}}
    level:
      initial: 0.1
      steps:
        - {t: 1.0, value: 0.5}
        - {t: 2.5, value: 0.7}
    joints: {constant: [0.0, 0.1, 0.2]}
    where: {constant: {xyz: [0.1, 0.2, 0.3], rpy_deg: [0, 0, 90]}}
    flag: {random: {p: 0.25, every_s: 0.1}}
    hold: {csv: {file: levels.csv, column: count, interpolate: hold}, initial: 2}
  B1:
    pressed: {initial: false, steps: [{t: 1.0, value: true}, {t: 1.2, value: false}]}
  L1:
    seen: {constant: RED}
