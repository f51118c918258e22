"""Drawing into sumo-gui over TraCI: overlay layers as SUMO polygons, the view following the
ego, and sumo-gui's own screenshots. Only meaningful on the GUI backend (``session.Backend``)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

import numpy as np

VIEW = "View #0"


@dataclass(frozen=True)
class LayerStyle:
    """How one overlay layer is drawn.

    Attributes:
        color: RGBA, 0-255 each.
        layer: SUMO drawing layer (higher is drawn on top; roads are at 0) [-].
        fill: filled polygons (else outlines).
        line_width: outline width [m].
    """

    color: tuple[int, int, int, int]
    layer: float
    fill: bool = True
    line_width: float = 0.4


#: the overlay layers occsim draws, bottom to top
LAYERS: dict[str, LayerStyle] = {
    "fov": LayerStyle((0, 110, 255, 255), 10.0, fill=False, line_width=0.5),
    "hidden": LayerStyle((230, 40, 40, 150), 11.0),
    "danger": LayerStyle((255, 170, 0, 170), 12.0),
}


class GuiView:
    """The overlays of one sumo-gui session. ``draw`` replaces a layer's polygons each tick."""

    def __init__(self, traci: ModuleType, layers: tuple[str, ...], follow: str | None = None, zoom: float = 180.0):
        self.traci = traci
        self.layers = tuple(layers)
        self._ids: dict[str, list[str]] = {name: [] for name in LAYERS}
        self._serial = 0
        if follow is not None:
            traci.gui.trackVehicle(VIEW, follow)
            traci.gui.setZoom(VIEW, zoom)

    def draw(self, layer: str, shapes: list[np.ndarray]) -> int:
        """Show ``shapes`` ((K, 2) outlines [m]) as the layer's polygons, removing the previous
        ones; a layer not enabled draws nothing. Returns how many polygons are shown."""
        if layer not in self.layers:
            return 0
        poly = self.traci.polygon
        for pid in self._ids[layer]:
            poly.remove(pid)
        self._ids[layer] = []
        style = LAYERS[layer]
        for shape in shapes:
            if len(shape) < 3:
                continue
            self._serial += 1
            pid = f"occsim_{layer}_{self._serial}"
            poly.add(pid, [(float(x), float(y)) for x, y in shape], style.color, fill=style.fill,
                     polygonType=f"occsim_{layer}", layer=style.layer, lineWidth=style.line_width)
            self._ids[layer].append(pid)
        return len(self._ids[layer])

    def screenshot(self, path: Path) -> None:
        """sumo-gui writes the view to ``path`` when it next renders (after the next step)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        self.traci.gui.screenshot(VIEW, str(path.resolve()))
