"""Seeing a run: a trace's fields as time series, plots of them, the Rerun recording.

- `series`: field paths (`c1.memory.track_p`, `c1.x_e.T_0E_c.z`), checked against the
  trace's header with did-you-mean, and their values over simulated time;
- `plot`: `redcube trace plot`, matplotlib figures of chosen fields over the behaviours;
- `rerun_log`: `redcube run --rerun FILE.rrd`, a recording for the Rerun viewer.
"""
