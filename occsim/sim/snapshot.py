"""Frozen per-tick snapshots of the simulation (what SUMO reports, in occsim's conventions:
footprint-centre positions, yaw in radians counter-clockwise from +x)."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Mapping

import numpy as np


class VehicleKind(str, Enum):
    """Why a vehicle is in the simulation."""

    BACKGROUND = "background"  # SUMO-driven traffic from flows or route files
    PARKED = "parked"          # roadside parked vehicle (an occluder)
    SCRIPTED = "scripted"      # observed vehicle with a scripted speed (e.g. the truck)
    PURSUER = "pursuer"        # hidden adversary


@dataclass(frozen=True)
class EgoPose:
    """Attributes:
        x, y: footprint centre [m].  z: elevation of the front bumper point SUMO reports [m].
        yaw: heading [rad] CCW from +x.  speed: [m/s].  lane: SUMO lane id ("" off-lane).
    """

    x: float
    y: float
    z: float
    yaw: float
    speed: float
    lane: str


@dataclass(frozen=True, eq=False)
class VehicleArrays:
    """Every vehicle but the ego, as parallel arrays (parked ones included).

    Attributes:
        ids: SUMO ids.
        kind: (N,) VehicleKind per vehicle.
        x, y: (N,) footprint centre [m].  z: (N,) elevation [m].
        yaw: (N,) heading [rad].  speed: (N,) [m/s].
        length, width: (N,) footprint [m].
        lane: (N,) SUMO lane id ("" when off-lane).
        lane_s: (N,) horizontal arc length of the footprint centre along ``lane`` [m].
    """

    ids: tuple[str, ...]
    kind: tuple[VehicleKind, ...]
    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    yaw: np.ndarray
    speed: np.ndarray
    length: np.ndarray
    width: np.ndarray
    lane: tuple[str, ...]
    lane_s: np.ndarray

    def __len__(self) -> int:
        return len(self.ids)

    def index(self, vid: str) -> int:
        return self.ids.index(vid)

    @staticmethod
    def empty() -> "VehicleArrays":
        z = np.zeros(0)
        return VehicleArrays((), (), z, z, z, z, z, z, z, (), z)


@dataclass(frozen=True, eq=False)
class Snapshot:
    """The state after one simulation step.

    Attributes:
        t: simulation time [s].
        ego: the ego's pose, or None before it is inserted.
        others: every other vehicle.
        sumo_collisions: ids of vehicles SUMO reported in a collision with the ego this step
            (a cross-check only; the footprint check is the collision signal).
        signals: traffic light id -> its state string (SUMO's characters, one per link), for
            the lights on the ego's route.
    """

    t: float
    ego: EgoPose | None
    others: VehicleArrays
    sumo_collisions: tuple[str, ...]
    signals: Mapping[str, str] = field(default_factory=dict)
