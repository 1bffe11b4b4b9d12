"""Off-screen RGB frames of the chair, with the goal and the odometry estimate drawn in."""

from __future__ import annotations

import mujoco
import numpy as np

from odometry.errors import ConfigError

#: Marker colours (RGBA): the active goal, the other waypoints, where odometry puts the chair.
GOAL_RGBA = (0.1, 0.8, 0.2, 0.7)
WAYPOINT_RGBA = (0.1, 0.5, 0.9, 0.4)
ESTIMATE_RGBA = (0.9, 0.2, 0.1, 0.8)
_EYE = np.eye(3).ravel()


class FrameRenderer:
    """A camera that follows the chair from behind and above.

    ``mujoco.Renderer`` needs an OpenGL context: headless Linux works with ``MUJOCO_GL=egl``
    set before mujoco is first imported.

    Args:
        model: The compiled chair model.
        width: Frame width [px].
        height: Frame height [px].
    """

    def __init__(self, model: mujoco.MjModel, width: int, height: int) -> None:
        try:
            self._renderer = mujoco.Renderer(model, height=height, width=width)
        except Exception as exc:  # the GL back-ends raise assorted types
            raise ConfigError(
                f"render_mode='rgb_array' needs OpenGL ({exc}); on a headless machine set "
                "MUJOCO_GL=egl before importing mujoco"
            ) from exc
        self._camera = mujoco.MjvCamera()
        self._camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        self._camera.distance = 4.0
        self._camera.elevation = -35.0

    def render(
        self,
        data: mujoco.MjData,
        chair_xy_heading: tuple[float, float, float],
        goal_xy: np.ndarray,
        waypoints_xy: np.ndarray,
        estimate_xy: tuple[float, float],
    ) -> np.ndarray:
        """One frame.

        Args:
            data: The simulation state to draw.
            chair_xy_heading: True chair pose ``(x [m], y [m], heading [rad])``, for the camera.
            goal_xy: The active waypoint [m], world frame.
            waypoints_xy: ``(N, 2)`` all waypoints [m], world frame.
            estimate_xy: Where odometry believes the chair is [m], world frame (the odometry
                frame is the start pose, which is the world origin).

        Returns:
            ``(height, width, 3)`` uint8 RGB image.
        """
        x, y, heading = chair_xy_heading
        self._camera.lookat[:] = (x, y, 0.4)
        self._camera.azimuth = float(np.degrees(heading)) + 180.0
        self._renderer.update_scene(data, camera=self._camera)
        scene = self._renderer.scene
        for wp in waypoints_xy:
            self._add_sphere(scene, (wp[0], wp[1], 0.05), 0.08, WAYPOINT_RGBA)
        self._add_sphere(scene, (goal_xy[0], goal_xy[1], 0.05), 0.15, GOAL_RGBA)
        self._add_sphere(scene, (estimate_xy[0], estimate_xy[1], 0.02), 0.06, ESTIMATE_RGBA)
        return self._renderer.render().copy()

    @staticmethod
    def _add_sphere(scene: mujoco.MjvScene, pos: tuple, radius: float, rgba: tuple) -> None:
        if scene.ngeom >= scene.maxgeom:
            return
        mujoco.mjv_initGeom(
            scene.geoms[scene.ngeom],
            type=mujoco.mjtGeom.mjGEOM_SPHERE,
            size=np.array([radius, 0.0, 0.0]),
            pos=np.asarray(pos, dtype=np.float64),
            mat=_EYE,
            rgba=np.asarray(rgba, dtype=np.float32),
        )
        scene.ngeom += 1

    def close(self) -> None:
        """Free the GL context."""
        self._renderer.close()
