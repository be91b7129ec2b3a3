devices:
  S1:
    lux: {csv: {file: lux_log.csv, time: t, column: lux}}
