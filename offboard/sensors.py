"""The sensors' registry (docs/ARCHITECTURE.md, "How to add a sensor"): the pattern, declared for
the sensing work (issue 21) to fill; nothing is registered here yet, and the sensor modules
(offboard/sense/*, sim/sensors.py, sim/sensing.py) are unchanged.

A sensor is named once and declares, as a `Sensor`:
  name         its `--sensor` / config name, e.g. "planar" (a range scan) or "depth" (a depth image);
  stream       the kind its datagrams decode to in offboard/sense/stream.py (`SensorStream.poll`'s kinds);
  to_points    (measurement, state) -> (N, 3) NED points of obstacle surface (offboard/sense/points.py);
  doc          one line for the docs.
The simulator's model of the same sensor (what it renders from the map and sends) registers on the
simulator's side under the same name: the companion never imports the simulator.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from .registry import Registry


@dataclass(frozen=True)
class Sensor:
    name: str
    stream: str
    to_points: Callable
    doc: str = ""


SENSORS: Registry[Sensor] = Registry("sensor")
