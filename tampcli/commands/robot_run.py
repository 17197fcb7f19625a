"""What the run file of a robot plan holds beyond a stream plan's: the motion on the robot
channels (tampcli/record/robot.py), the scene file, and the tamp.robot metadata."""
from __future__ import annotations

from pathlib import Path

from .plan_output import RunContents


def robot_record(plan, geometry, contents: RunContents) -> None:
    """Add to `contents` the motion of `plan`, a plan made with a stream module's GEOMETRY
    (tampcli.geometry.streams.GeometricStreams); nothing for any other plan."""
    from ..geometry.execution import ExecutionError, execution, is_robot_plan
    from ..geometry.streams import GeometricStreams

    if not isinstance(geometry, GeometricStreams) or not is_robot_plan(plan):
        return
    from ..record.robot import PERIOD, frames_from_segments, robot_channels

    try:
        segments = execution(plan)
    except ExecutionError as exc:       # the plan is still worth recording; its motion is not
        contents.warnings.append(f"the run file records no robot motion: {exc}")
        return
    scene, world = geometry.scene, geometry.world
    with world.saved():                 # the streams' world: later calls must find it as it was
        frames = frames_from_segments(world, segments, PERIOD)
        contents.channels = (*contents.channels, *robot_channels(scene, world, frames, segments=segments))
    if scene.path is not None:          # the text the plan was made on
        scene_file = scene_input(scene)
        if scene_file is not None:
            contents.inputs["scene"] = scene_file
    contents.metadata["robot"] = {
        "name": scene.robot.name, "urdf": scene.robot.urdf, "joints": list(world.joint_names),
        "end_effector": world.link_names[world.ee_link], "period": PERIOD, "frames": len(frames),
        "duration": segments[-1].end_time if segments else 0.0}
    if len(scene.robots) > 1:           # each one's joints and hand as the channels name them
        from ..record.robot import joint_prefix

        contents.metadata["robot"]["robots"] = [
            {"name": arm.robot.name, "urdf": arm.robot.urdf,
             "joints": [joint_prefix(arm) + n for n in arm.joint_names],
             "end_effector": joint_prefix(arm) + arm.link_names[arm.ee_link]} for arm in world.arms.values()]


def scene_input(scene):
    """The scene file as the run file stores it (None for a scene without its text)."""
    from ..record import InputFile

    if scene.source is None:
        return None
    return InputFile("scene", Path(scene.path or "scene.json").name, scene.source)
