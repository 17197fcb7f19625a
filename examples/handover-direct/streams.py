"""The hand-to-hand handover example's stream code: tamp's pybullet/OMPL streams on the scene
beside this file, with grasps near the bar's ends (two hands hold it at once) and the handover
made over the gap between the tables."""
from functools import partial

from tampcli.geometry.grasps import box_grasps
from tampcli.geometry.poses import Pose
from tampcli.geometry.streams import GeometricStreams

GEOMETRY = GeometricStreams.next_to(__file__)
HANDOVER_AT = Pose.translation(0.6, 0.0, 1.0)      # over the gap, the bar level
END = 0.06                                         # m from the bar's centre: where a hand holds it


def end_grasps(obj: str, rng=None):
    """Top grasps across the bar (the fingers close on its 4 cm), one near each end, in random order."""
    body = GEOMETRY.scene.body(obj)
    across = [g for g in box_grasps(obj, body.shape, GEOMETRY.scene.robot.gripper, kinds=("top",))
              if abs(g.width - min(body.shape.size)) < 1e-9]
    out = []
    for g in across:
        for dx in (-END, END):
            shift = Pose.translation(dx, 0.0, 0.0)
            out.append(type(g)(g.object, g.kind, shift * g.tool_in_object, shift * g.approach_in_object, g.width))
    GEOMETRY._rng_of(rng).shuffle(out)
    yield from out


STREAMS = GEOMETRY.streams()
STREAMS["sample-grasp"] = end_grasps
STREAMS["plan-meeting"] = STREAMS["plan-parting"] = GEOMETRY.plan_team_motion
STREAMS["plan-handover"] = partial(GEOMETRY.plan_handover, around=HANDOVER_AT, taker_grasps=end_grasps)
values = GEOMETRY.values
from_json = GEOMETRY.from_json
