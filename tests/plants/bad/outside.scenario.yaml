devices:
  S1:
    lux: {csv: {file: /etc/passwd, time: t, column: lux}}
