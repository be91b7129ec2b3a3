# lux_cr.csv ends its lines with CR alone (an old Mac's text file).
devices:
  S1:
    lux: {csv: {file: lux_cr.csv}}
