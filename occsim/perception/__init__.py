"""The occlusion layer: what the ego's sensor sees (docs/DESIGN.md §1.3).

Modules (import them directly; nothing is imported or compiled here):
    occluders   vehicle footprints and static polygons packed for the kernel
    terrain     the road surface as an occluder (blind summits)
    visibility  Sensor, LaneSamples, lane_visibility -> LaneVisibility, visible_points
    cleared     LaneClearing: a pose's visible-or-occupied runs in one kernel call (predicted FOV)
    fov         the FOV polygon for figures; occluder prediction for the predicted FOV
    reference   the shapely reference implementation the kernel must match
    sumo_polys  static polygons from SUMO additional files
"""
