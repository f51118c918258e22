"""Seeded background traffic: a temporary SUMO route file with vehicle types and Poisson flows."""

from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import quoteattr

from occsim.scenarios.model import FlowSpec

BACKGROUND_TYPE = "occsim_bg"


def write_flow_file(flows: tuple[FlowSpec, ...], path: Path, end_s: float, decel: float = 4.0,
                    emergency_decel: float = 8.0) -> Path:
    """Write flows with exponentially distributed headways (SUMO draws them from ``--seed``).
    ``decel``: the braking SUMO's car following plans with (the ODD's d_obs) [m/s^2];
    ``emergency_decel``: the most it brakes at all (d_max, which only the ego's followers may
    use) [m/s^2]."""
    lines = ['<?xml version="1.0" encoding="UTF-8"?>', "<routes>",
             f'    <vType id="{BACKGROUND_TYPE}" vClass="passenger" length="4.5" width="1.8" '
             f'accel="2.6" decel="{decel:g}" emergencyDecel="{emergency_decel:g}" sigma="0.5" speedFactor="1" '
             'speedDev="0" lcOpposite="0" color="0.3,0.5,1"/>']
    for i, f in enumerate(flows):
        if f.rate_vph <= 0:
            continue
        rate_per_s = f.rate_vph / 3600.0
        edges = " ".join(f.route)
        lines.append(f'    <flow id="bg{i}" type="{BACKGROUND_TYPE}" begin="0" end="{end_s:.1f}" '
                     f'period="exp({rate_per_s:.6f})" departLane="best" departPos="base" '
                     f'departSpeed="{f.speed_mps:.2f}" route={quoteattr("bg_route" + str(i))}/>')
        lines.insert(3, f'    <route id="bg_route{i}" edges={quoteattr(edges)}/>')
    lines.append("</routes>")
    path.write_text("\n".join(lines) + "\n")
    return path
