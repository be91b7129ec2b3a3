"""Plants for the corpus of bad plant uses: each one wrong in one way."""

from __future__ import annotations

from redcube.plants import Plant, channel, effector, receptor


class Slow(Plant):
    """A lamp and a light sensor that can only be served every 100 ms."""

    devices = {
        "L1": effector({"on": channel("bool")}, periods=(100,)),
        "S1": receptor({"lux": channel("float", "lx")}, periods=(100, 200)),
    }

    def sense(self, device):
        return {"lux": 0.0}

    def advance(self, ms):
        pass


class BrokenStart(Slow):
    """Raises while starting, as a plant with a bug in its constructor would."""

    def __init__(self, request):
        super().__init__(request)
        raise RuntimeError("the lamp's driver is not connected")


class BadDeclare(Slow):
    """Raises while declaring its devices."""

    @classmethod
    def declare_devices(cls, params, spec_devices):
        return {"L1": params["lamps"]}


class Thing:
    """Not a plant at all."""
