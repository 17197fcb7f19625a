"""Collision queries: free and colliding configurations, named contacts, self-collision, held objects."""

from tampcli.geometry.poses import Pose

DOWN_INTO_TABLE = (0.0, 1.5, 0.0, -0.5, 0.0, 2.0, 0.8)       # the fingertips 3 cm into the table top
FOLDED = (0.0, 0.0, 0.0, -3.0, 0.0, 0.2, 0.0)                # the forearm folded onto the upper arm


def test_start_is_free_and_checks_count(world):
    before = world.checker.checks
    assert world.checker.conf_free(world.start_conf)
    assert world.checker.contacts(world.start_conf) == []
    assert world.checker.checks == before + 1


def test_hand_in_the_table_is_named(world):
    assert not world.checker.conf_free(DOWN_INTO_TABLE)
    contacts = world.checker.contacts(DOWN_INTO_TABLE)
    assert contacts and all(c.depth > world.checker.tolerance for c in contacts)
    assert any(c.b == "table" and c.a.startswith("robot/panda_") for c in contacts)


def test_self_collision_is_caught_but_neighbours_are_ignored(world):
    assert not world.checker.conf_free(FOLDED)
    pairs = {(c.a, c.b) for c in world.checker.contacts(FOLDED)}
    assert all(a.startswith("robot/") and b.startswith("robot/") for a, b in pairs)
    links = {v: k for k, v in world.link_names.items()}
    disabled = world.checker.disabled_self_pairs
    assert (links["panda_link3"], links["panda_link4"]) in disabled          # parent and child
    assert (links["panda_link7"], links["panda_hand"]) in disabled           # one rigid part
    assert (links["panda_leftfinger"], links["panda_rightfinger"]) not in disabled


def test_robot_against_a_movable_object(world):
    q_free = world.start_conf
    tool = world.tool_pose(q_free)
    with world.saved():
        # Put the box where the hand is: now the start configuration collides with it.
        world.set_pose("box", tool)
        assert not world.checker.conf_free(q_free)
        assert any(c.b == "box" or c.a == "box" for c in world.checker.contacts(q_free))
    assert world.checker.conf_free(q_free)


def test_a_held_object_collides_with_everything_but_the_hand(world):
    grasp = Pose((0, 0, 0.03), (1, 0, 0, 0))
    attachment = world.attachment_for("box", grasp)
    with world.placed(attachment=attachment):
        # Held between the fingers it overlaps the hand: that is not a collision.
        assert world.checker.conf_free(world.start_conf)
        tool = world.tool_pose(world.start_conf)
        world.set_pose("cup", tool * grasp.inverse())     # the cup where the held box is
        assert not world.checker.conf_free(world.start_conf)
        assert {"box", "cup"} <= {n for c in world.checker.contacts(world.start_conf) for n in (c.a, c.b)}


def test_object_pose_tests(world):
    box, cup = world.pose("box"), world.pose("cup")
    assert world.checker.poses_free("box", box, "cup", cup)
    assert not world.checker.poses_free("box", box, "cup", Pose.translation(*box.position))
    # Resting on the table touches it, sinking into it does not pass.
    assert world.checker.pose_free("box", box, ["table"])
    assert not world.checker.pose_free("box", Pose.translation(0.5, 0.2, 0.73), ["table"])


def test_the_arm_may_not_graze_a_standing_object_though_objects_may_rest_on_the_table(world):
    # A graze shallower than the tolerance still pushes the object in the physics replay.
    p, q = world.p, world.start_conf
    with world.saved():
        world.set_conf(q)
        hand = world.link_pose(world.ee_link)
        world.set_pose("box", Pose.translation(hand.position[0] + 0.2, hand.position[1], hand.position[2]))
        box = world.body_ids["box"]
        closest = min(p.getClosestPoints(box, world.robot_id, 1.0, physicsClientId=world.client), key=lambda c: c[8])
        normal, gap = closest[7], closest[8]          # normal on the robot, pointing to the box
        pose = world.pose("box")
        graze = gap + 0.0005                          # 0.5 mm into the arm: under the 1 mm tolerance
        world.set_pose("box", Pose.of(tuple(x - n * graze for x, n in zip(pose.position, normal)), pose.orientation))
        assert not world.checker.conf_free(q)
        contacts = world.checker.contacts(q)
        assert contacts and {"box"} & {contacts[0].a, contacts[0].b}
        assert contacts[0].depth < world.checker.tolerance
    assert world.checker.conf_free(q)


def test_a_held_object_keeps_the_motion_clearance_from_a_standing_one(world):
    """A held box passing 0.3 mm from the standing cup: no overlap, so validation's check passes
    it, but physics would knock the cup over; the planner's check (a clearance) refuses it."""
    grasp = Pose((0, 0, 0.03), (1, 0, 0, 0))
    attachment = world.attachment_for("box", grasp)
    p, q = world.p, world.start_conf
    with world.placed(attachment=attachment):
        box_pose = world.tool_pose(q) * grasp.inverse()
        world.set_pose("cup", Pose.translation(box_pose.position[0] + 0.5, box_pose.position[1], box_pose.position[2]))
        world.set_conf(q)
        box, cup = world.body_ids["box"], world.body_ids["cup"]
        gap = min(c[8] for c in p.getClosestPoints(box, cup, 1.0, physicsClientId=world.client))
        # the cup moved towards the box until 0.3 mm is left between them
        world.set_pose("cup", Pose.translation(box_pose.position[0] + 0.5 - gap + 0.0003, box_pose.position[1],
                                               box_pose.position[2]))
        assert world.checker.compile()(q)
        assert world.checker.compile(against="cup")(q)
        assert not world.checker.compile(clearance=0.005)(q)
        assert not world.checker.compile(against="cup", clearance=0.005)(q)
        assert world.checker.compile(against="table", clearance=0.005)(q)     # only standing objects
