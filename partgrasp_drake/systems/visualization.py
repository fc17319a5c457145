"""Meshcat helpers: where the viewer's camera looks.

Meshcat opens on its default view from several metres away, where the table and the
gripper fill about 1 % of the picture. ``frame_workspace`` points the camera at the
workspace instead: the table top around the object and the gripper's path above it.
Called before a trial records, it frames both the live view and the ``StaticHtml``
replay (the camera is part of the scene the HTML restores).
"""

from __future__ import annotations

import math

import numpy as np


def workspace_camera(table_top_z: float, X_WO, *, distance: float = 0.9,
                     elevation_deg: float = 35.0, azimuth_deg: float = -60.0,
                     target_height: float = 0.10) -> tuple[np.ndarray, np.ndarray]:
    """``(p_WC, p_WT)``: a camera position and the target it looks at, in W.

    The target is above the object's (x, y) (``X_WO``, 4x4, as it rests), ``target_height``
    over the table top (``table_top_z``): between the table and the grasp, so that the
    gripper's path down to the object and back up stays in view. The camera is
    ``distance`` from the target, ``elevation_deg`` above the horizontal, at
    ``azimuth_deg`` about +z from +x of W (the default, -60°, looks from the front
    left, across the fingers' closing direction, x of W).
    """
    X_WO = np.asarray(X_WO, float)
    p_WT = np.array([X_WO[0, 3], X_WO[1, 3], table_top_z + target_height])
    el, az = math.radians(elevation_deg), math.radians(azimuth_deg)
    direction = np.array([math.cos(el) * math.cos(az), math.cos(el) * math.sin(az),
                          math.sin(el)])
    return p_WT + distance * direction, p_WT


def frame_workspace(meshcat, table_top_z: float, X_WO, **kw) -> None:
    """Points ``meshcat``'s camera at the workspace (see ``workspace_camera``)."""
    p_WC, p_WT = workspace_camera(table_top_z, X_WO, **kw)
    meshcat.SetCameraPose(p_WC, p_WT)
