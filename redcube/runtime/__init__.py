"""The generic multi-rate interpreter: buffers, the behaviour loop, the scheduler, tracing."""
