"""The streams of continuous-blocks: 2-D geometry of blocks on a line and a gripper above them.

A block is a 2 x 2 square; its pose (x, 0) is the middle of its bottom edge. A region is an
interval (lo, hi) of the line; a block is in it when [x - 1, x + 1] lies inside. The gripper
is a 1 x 1 square at its configuration (x, y); it holds a block from above with the one
grasp (0, -2.5), so it stands at (x, 2.5) over a block at (x, 0). It moves straight up to
the carry height (5), across, and down. Moving costs 10 plus the L1 distance; pick and
place cost 1 (the problem's handling-cost).
"""
from __future__ import annotations

BLOCK_HALF_WIDTH = 1.0
BLOCK_HEIGHT = 2.0
GRIPPER_HALF = 0.5
GRASP = (0.0, -2.5)
CARRY_HEIGHT = 5.0
MOVE_COST = 10.0

# the "blocked" instance: a at 0 must go into red, b at 7.5 sits where a would fit, c at -9
VALUES = {
    "grey": (-10.0, 10.0),
    "red": (5.0, 10.0),
    "q0": (-5.0, 6.0),
    "pa": (0.0, 0.0),
    "pb": (7.5, 0.0),
    "pc": (-9.0, 0.0),
}


def sample_placement(block, region, rng):
    """Poses of `block` inside `region`, uniformly at random, without end."""
    lo, hi = region[0] + BLOCK_HALF_WIDTH, region[1] - BLOCK_HALF_WIDTH
    if lo > hi:
        return                                  # the region is narrower than a block
    while True:
        yield (round(rng.uniform(lo, hi), 3), 0.0)


def sample_grasp(block):
    return GRASP


def inverse_kinematics(block, pose, grasp):
    return (pose[0] - grasp[0], pose[1] - grasp[1])


def plan_motion(q1, q2):
    """The waypoints: up (or down) to the carry height, across, down to q2."""
    return (q1, (q1[0], CARRY_HEIGHT), (q2[0], CARRY_HEIGHT), q2)


def test_cfree(block1, pose1, block2, pose2):
    return block1 == block2 or abs(pose1[0] - pose2[0]) >= 2 * BLOCK_HALF_WIDTH


def test_region(block, pose, region):
    return region[0] <= pose[0] - BLOCK_HALF_WIDTH and pose[0] + BLOCK_HALF_WIDTH <= region[1]


# decided as soon as a pose is real, the start poses too; never assumed for a pose not sampled
# yet, whose region is the one its sampler certifies
test_region.eager = True
test_region.optimistic = False


def test_traj_free(traj, fluents=()):
    """The square the gripper sweeps along each segment overlaps no block's square.

    `fluents` holds ("at-pose", block, pose) for every block standing somewhere now."""
    for _, block, pose in fluents:
        bx0, bx1 = pose[0] - BLOCK_HALF_WIDTH, pose[0] + BLOCK_HALF_WIDTH
        by0, by1 = pose[1], pose[1] + BLOCK_HEIGHT
        for (x0, y0), (x1, y1) in zip(traj, traj[1:]):
            sx0, sx1 = min(x0, x1) - GRIPPER_HALF, max(x0, x1) + GRIPPER_HALF
            sy0, sy1 = min(y0, y1) - GRIPPER_HALF, max(y0, y1) + GRIPPER_HALF
            if sx0 < bx1 and bx0 < sx1 and sy0 < by1 and by0 < sy1:
                return False
    return True


def distance(q1, q2):
    return MOVE_COST + abs(q1[0] - q2[0]) + abs(q1[1] - q2[1])
