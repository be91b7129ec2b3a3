devices:
  S1:
    lux: {csv: {file: lux_cells.csv, time: t, column: lux}}
