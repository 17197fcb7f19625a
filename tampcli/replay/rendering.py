"""Drawing a robot run's recorded frames with pybullet's software renderer (no GPU, no display)
into a GIF or a folder of PNGs (gif.py, png.py: no imaging library needed).
"""
from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from ..geometry.scene import Scene
from ..record.robot import Frame

WIDTH, HEIGHT = 320, 240
FPS = 10


@dataclass(frozen=True, slots=True)
class Camera:
    view: tuple[float, ...]
    projection: tuple[float, ...]
    width: int = WIDTH
    height: int = HEIGHT


def fit_camera(world, width: int = WIDTH, height: int = HEIGHT, yaw: float = 70.0, pitch: float = -35.0,
               fov: float = 45.0, fill: float = 0.9) -> Camera:
    """A camera in front of the robot, looking down at the scene's working volume so that the
    volume's corners fill `fill` of the picture.

    The volume is every body's bounds cut off a little below the lowest movable object and the
    robot's base: what happens is on the tables, and their legs would only push the camera back.
    The distance is searched (the corners projected with pybullet's own matrices), then the
    target is moved so that the corners are centred, and the distance searched again."""
    import numpy as np

    p, cid = world.p, world.client
    floor = min([p.getAABB(world.body_ids[n], -1, physicsClientId=cid)[0][2] for n in world.movable]
                + [r.base.position[2] for r in world.scene.robots]) - 0.1
    lo, hi = [math.inf] * 3, [-math.inf] * 3
    for bid in world.body_ids.values():
        for link in range(-1, p.getNumJoints(bid, physicsClientId=cid)):
            a, b = p.getAABB(bid, link, physicsClientId=cid)
            lo = [min(x, y) for x, y in zip(lo, a)]
            hi = [max(x, y) for x, y in zip(hi, b)]
    lo[2], hi[2] = max(lo[2], floor), max(hi[2], floor + 0.1)
    corners = np.array([(x, y, z, 1.0) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    radius = max(0.1, math.dist(lo, hi) / 2)
    projection = p.computeProjectionMatrixFOV(fov, width / height, radius / 20, radius * 20, physicsClientId=cid)
    P = np.array(projection).reshape(4, 4).T          # pybullet's matrices are column-major

    def view_of(target, distance):
        return p.computeViewMatrixFromYawPitchRoll(list(target), distance, yaw, pitch, 0.0, 2, physicsClientId=cid)

    def extent(target, distance):
        clip = corners @ (P @ np.array(view_of(target, distance)).reshape(4, 4).T).T
        ndc = clip[:, :2] / clip[:, 3:4]
        return ndc.min(axis=0), ndc.max(axis=0), (clip[:, 3] > 0).all()

    def search(target):
        near, far = radius * 0.2, radius * 20
        for _ in range(40):
            mid = (near + far) / 2
            low, high, in_front = extent(target, mid)
            if in_front and max(-low.min(), high.max()) <= fill:
                far = mid
            else:
                near = mid
        return far

    target = np.array([(a + b) / 2 for a, b in zip(lo, hi)])
    distance = search(target)
    low, high, _ = extent(target, distance)
    V = np.array(view_of(target, distance)).reshape(4, 4).T
    right, up = V[0, :3], V[1, :3]                     # the camera's axes in the world
    depth = distance                                   # the target's distance from the eye
    half_h = math.tan(math.radians(fov) / 2) * depth
    shift = (high + low) / 2
    target = target + right * shift[0] * half_h * width / height + up * shift[1] * half_h
    distance = search(target)
    return Camera(tuple(view_of(target, distance)), tuple(projection), width, height)


def render_frames(scene: Scene, frames: Sequence[Frame], *, fps: float = FPS, width: int = WIDTH,
                  height: int = HEIGHT):
    """RGB images (height x width x 3, uint8) of the frames, `fps` a second of plan time."""
    import numpy as np

    from ..geometry.world import World

    if not frames:
        return []
    from ..record.robot import joint_prefix

    with World(scene) as world:
        p, cid = world.p, world.client
        index = {joint_prefix(arm) + p.getJointInfo(arm.robot_id, j, physicsClientId=cid)[1].decode(): (arm.robot_id, j)
                 for arm in world.arms.values() for j in range(p.getNumJoints(arm.robot_id, physicsClientId=cid))}
        camera = fit_camera(world, width, height)
        images = []
        next_time = frames[0].time
        for k, frame in enumerate(frames):
            if frame.time + 1e-9 < next_time and k != len(frames) - 1:
                continue
            next_time += 1.0 / fps
            for name, value in frame.joints.items():
                if name in index:
                    p.resetJointState(*index[name], value, physicsClientId=cid)
            for name, pose in frame.poses.items():
                world.set_pose(name, pose)
            _, _, rgba, _, _ = p.getCameraImage(width, height, camera.view, camera.projection,
                                                renderer=p.ER_TINY_RENDERER, shadow=0,
                                                lightDirection=(1.0, 1.0, 2.0), physicsClientId=cid)
            images.append(np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3].copy())
        return images


def is_folder_target(path: str | Path) -> bool:
    """`--render` into a folder of PNGs: an existing folder, a path ending in '/', or no suffix."""
    text = str(path)
    return text.endswith(("/", "\\")) or Path(text).is_dir() or not Path(text).suffix


def render(scene: Scene, frames: Sequence[Frame], path: str | Path, *, fps: float = FPS,
           width: int = WIDTH, height: int = HEIGHT) -> tuple[Path, int]:
    """Draw the frames into a GIF (`*.gif`) or a folder of PNGs; (what was written, image count)."""
    from . import gif, png

    folder = is_folder_target(path)
    if not folder and Path(str(path)).suffix.lower() != ".gif":
        raise ValueError(f"{path}: give a .gif file or a folder (a path ending in '/') for PNG frames")
    images = render_frames(scene, frames, fps=fps, width=width, height=height)
    if folder:
        return png.write_frames(path, images), len(images)
    return gif.write_gif(path, images, delay=1.0 / fps), len(images)
