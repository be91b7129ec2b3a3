devices:
  S1:
    lux:
      steps:
        - {t: 2.0, value: 100.0}
        - {t: 1.0, value: 300.0}
