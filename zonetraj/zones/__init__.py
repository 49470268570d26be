"""Zone analysis: the nonzero elements of M, S and K, their extrema and moduli over the
workspace, the zone they mark, its file (zone.json) and placing configurations in it.
Figures: :mod:`zonetraj.zones.plots` (imports matplotlib)."""

from zonetraj.zones.analysis import (
    AUTO_SHARE,
    DEFAULT_ALPHA,
    DEFAULT_COMBINE,
    DEFAULT_GRID,
    SELECTIONS,
    SELECTIVE_SHARE,
    Selection,
    ZoneOptions,
    analyze,
    build_zone,
    zone_on,
)
from zonetraj.zones.controls import CONTROLS, ControlRegion, complement_of, control_regions, parse_controls
from zonetraj.zones.elements import Element, element_name, element_unit, find_element, list_elements
from zonetraj.zones.extrema import ElementExtrema, StationaryPoint, element_extrema, moduli
from zonetraj.zones.measures import MEASURES, ZONE_MEASURES, InertiaMeasures, MeasureExtremes, inertia_measures
from zonetraj.zones.placement import pairs_in_zone, prefer_in_zone, project_into_zone
from zonetraj.zones.results import ElementReport, ZoneAnalysis, load_zone, load_zone_analysis
from zonetraj.zones.zone import COMBINATIONS, Combination, Smoothing, Zone, ZoneGrid, ZoneLike, ZoneSamples, ZoneTerm

__all__ = ["AUTO_SHARE", "COMBINATIONS", "CONTROLS", "DEFAULT_ALPHA", "DEFAULT_COMBINE", "DEFAULT_GRID", "MEASURES",
           "SELECTIONS", "SELECTIVE_SHARE", "ZONE_MEASURES", "Combination", "ControlRegion", "Element",
           "ElementExtrema", "ElementReport", "InertiaMeasures", "MeasureExtremes", "Selection", "Smoothing",
           "StationaryPoint", "Zone", "ZoneAnalysis", "ZoneGrid", "ZoneLike", "ZoneOptions", "ZoneSamples", "ZoneTerm",
           "analyze", "build_zone", "complement_of", "control_regions", "element_extrema", "element_name",
           "element_unit", "find_element", "inertia_measures", "list_elements", "load_zone", "load_zone_analysis",
           "moduli", "pairs_in_zone", "parse_controls", "prefer_in_zone", "project_into_zone", "zone_on"]
