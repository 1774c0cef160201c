"""The robot's 16 x 12 colour retina (Arie et al. 2011 Sec 3.1).

Each cell holds one of four values: 0 (other), 0.375 (green), 0.625 (blue), 0.875 (red). The
real HOAP-3 camera is 320 x 240; 16 x 12 is that divided by 20, and each cell is read at the centre
of its 20 x 20 block. By default no renderer is needed: one `mujoco.mj_multiRay` call casts the
192 rays from the head camera through the cell centres and the first visual geom each ray meets
gives the cell's class (the head's own geoms are excluded). `render_classes` reads the same
classes from an OpenGL segmentation render, for pictures and for checking the two agree.
"""

from __future__ import annotations

import mujoco
import numpy as np

from robots.model import CLASS_VALUES, SceneModel

WIDTH, HEIGHT = 16, 12
VISUAL_GROUP = 2


def _geomgroup() -> np.ndarray:
    g = np.zeros(6, dtype=np.uint8)
    g[VISUAL_GROUP] = 1
    return g


class RayRetina:
    """Ray-cast retina of camera `camera` (default the head's `eye`)."""

    def __init__(self, scene: SceneModel, camera: str = "eye", width: int = WIDTH,
                 height: int = HEIGHT):
        m = scene.model
        self.scene = scene
        self.width, self.height = width, height
        self.cam = scene.id(mujoco.mjtObj.mjOBJ_CAMERA, camera)
        self.exclude = int(m.cam_bodyid[self.cam])
        fovy = np.deg2rad(m.cam_fovy[self.cam])
        ty = np.tan(fovy / 2)
        tx = ty * width / height
        # Cell centres in the camera frame (MuJoCo cameras look along -z, y up, x right).
        u = ((np.arange(width) + 0.5) / width * 2 - 1) * tx
        v = (1 - (np.arange(height) + 0.5) / height * 2) * ty
        uu, vv = np.meshgrid(u, v)
        dirs = np.stack([uu, vv, -np.ones_like(uu)], axis=-1).reshape(-1, 3)
        self._dirs_cam = dirs / np.linalg.norm(dirs, axis=1, keepdims=True)
        self._group = _geomgroup()
        # the robot's own geoms (every body under its chest): the robot knows its own body in
        # view from its kinematics, so a cell it covers is not someone else's
        chest = scene.id(mujoco.mjtObj.mjOBJ_BODY, "chest")
        own_body = np.zeros(m.nbody, bool)
        for b in range(m.nbody):
            c = b
            while c > 0 and c != chest:
                c = m.body_parentid[c]
            own_body[b] = c == chest
        self.own_geom = np.append(own_body[m.geom_bodyid], False)   # [-1]: no geom
        n = width * height
        self._geomid = np.zeros(n, dtype=np.int32)
        self._dist = np.zeros(n)
        self._vec = np.zeros(3 * n)

    def geom_ids(self, data: mujoco.MjData) -> np.ndarray:
        """Id of the first visual geom on each cell's ray (-1 for none), row-major (12 x 16)."""
        R = data.cam_xmat[self.cam].reshape(3, 3)
        self._vec[:] = (self._dirs_cam @ R.T).ravel()
        mujoco.mj_multiRay(self.scene.model, data, data.cam_xpos[self.cam], self._vec,
                           self._group, True, self.exclude, self._geomid, self._dist, None,
                           self.width * self.height, 5.0)  # cutoff (m): the whole scene
        return self._geomid.reshape(self.height, self.width).copy()

    def classes(self, data: mujoco.MjData, ids: np.ndarray | None = None) -> np.ndarray:
        """Colour class (0..3) of each cell, (12, 16) int8."""
        ids = self.geom_ids(data) if ids is None else ids
        cls = np.where(ids >= 0, self.scene.geom_class[np.maximum(ids, 0)], 0)
        return cls.astype(np.int8)

    def own(self, ids: np.ndarray) -> np.ndarray:
        """(12, 16) bool: the cells that show the robot's own body."""
        return self.own_geom[ids]

    def __call__(self, data: mujoco.MjData) -> np.ndarray:
        """Vv: the retina as the paper's values, flattened row-major to 192."""
        return CLASS_VALUES[self.classes(data)].ravel()


def red_centroid(classes: np.ndarray) -> np.ndarray | None:
    """(col, row) centroid of the red cells in cell units from the top left; None if none."""
    rows, cols = np.nonzero(classes == 3)
    if rows.size == 0:
        return None
    return np.array([cols.mean() + 0.5, rows.mean() + 0.5])


def render_classes(renderer: mujoco.Renderer, scene: SceneModel, data: mujoco.MjData,
                   camera: str = "eye", width: int = WIDTH, height: int = HEIGHT) -> np.ndarray:
    """The retina's classes read from an OpenGL segmentation render of the same camera.

    The renderer's image is sampled at the centre pixel of each cell's block, which is where
    `RayRetina` casts its ray, and only visual geoms (group 2) are drawn, as for the rays.
    """
    opt = mujoco.MjvOption()
    opt.geomgroup[:] = 0
    opt.geomgroup[VISUAL_GROUP] = 1
    renderer.enable_segmentation_rendering()
    try:
        renderer.update_scene(data, camera=camera, scene_option=opt)
        seg = renderer.render()
    finally:
        renderer.disable_segmentation_rendering()
    H, W = seg.shape[:2]
    rows = ((np.arange(height) + 0.5) * H / height).astype(int)
    cols = ((np.arange(width) + 0.5) * W / width).astype(int)
    ids, types = seg[rows][:, cols, 0], seg[rows][:, cols, 1]
    is_geom = (ids >= 0) & (types == int(mujoco.mjtObj.mjOBJ_GEOM))
    cls = np.where(is_geom, scene.geom_class[np.clip(ids, 0, scene.model.ngeom - 1)], 0)
    return cls.astype(np.int8)
