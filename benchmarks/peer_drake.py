"""Drake's KinematicTrajectoryOptimization on bench_motion.py's queries: a benchmark peer only.

    PEER_PYTHON benchmarks/peer_drake.py QUERIES.json RESULTS.json

Run with a Python that has `drake` (pip install drake, in a virtual environment of its own: tamp
never depends on it). Each query's scene is rebuilt in a MultibodyPlant (the same Panda URDF,
the boxes and cylinders where the snapshot has them, a held object on the end-effector link,
excluded from colliding with the robot), and solved as Drake's manipulation notes do: a B-spline
of 10 control points, duration and path-length costs, position and velocity bounds, the ends
fixed at rest; first without collisions from the straight line, then again with a minimum
distance at 48 points inside the path (1 cm, or less where an end is closer: the ends are given). Each result is the spline sampled at 64 points;
bench_motion.py checks it with tamp's own collision checker.
"""
from __future__ import annotations

import logging
import sys
import time

import numpy as np
from peer_io import answer_queries
from pydrake.all import (
    AddMultibodyPlantSceneGraph,
    Box,
    CollisionFilterDeclaration,
    CoulombFriction,
    Cylinder,
    DiagramBuilder,
    GeometrySet,
    KinematicTrajectoryOptimization,
    MinimumDistanceLowerBoundConstraint,
    Parser,
    Quaternion,
    RigidTransform,
    RotationMatrix,
    Solve,
)

CONTROL_POINTS = 10
COLLISION_SAMPLES = 50
SAMPLES = 64


def _transform(pose: dict) -> RigidTransform:
    x, y, z, w = pose["quat"]
    return RigidTransform(RotationMatrix(Quaternion(w, x, y, z)), pose["xyz"])


def _shape(body: dict):
    if "box" in body:
        return Box(*body["box"])
    return Cylinder(body["cylinder"]["radius"], body["cylinder"]["height"])


def build(query: dict):
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
    parser = Parser(plant)
    parser.package_map().Add("meshes", query["urdf_dir"] + "/meshes")
    robot = parser.AddModels(query["urdf"])[0]
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName(query["base_link"], robot), _transform(query["base"]))
    friction = CoulombFriction(0.9, 0.8)
    for k, body in enumerate(query["bodies"]):
        plant.RegisterCollisionGeometry(plant.world_body(), _transform(body["pose"]), _shape(body), f"b{k}", friction)
    held = None
    if query.get("held") is not None:
        link = plant.GetBodyByName(query["held"]["link"], robot)
        held = plant.RegisterCollisionGeometry(link, _transform(query["held"]["pose"]), _shape(query["held"]),
                                               "held", friction)
    plant.Finalize()
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    if held is not None:
        robot_geometry = [g for index in plant.GetBodyIndices(robot)
                          for g in plant.GetCollisionGeometriesForBody(plant.get_body(index)) if g != held]
        scene_graph.collision_filter_manager(scene_graph.GetMyMutableContextFromRoot(context)).Apply(
            CollisionFilterDeclaration().ExcludeBetween(GeometrySet(held), GeometrySet(robot_geometry)))
    return plant, diagram, context


def solve(query: dict) -> dict:
    begin = time.perf_counter()
    plant, diagram, context = build(query)
    plant_context = plant.GetMyContextFromRoot(context)
    names = query["joint_names"]
    fixed = query["fixed_joints"]                     # the fingers, held where they are
    index = {}
    for j in plant.GetJointIndices():
        joint = plant.get_joint(j)
        if joint.num_positions() == 1:
            index[joint.name()] = joint.position_start()
    n = plant.num_positions()

    def full(q):
        out = np.zeros(n)
        for name, value in fixed.items():
            out[index[name]] = value
        for name, value in zip(names, q):
            out[index[name]] = value
        return out

    start, goal = full(query["start"]), full(query["goal"])
    lower, upper = plant.GetPositionLowerLimits().copy(), plant.GetPositionUpperLimits().copy()
    for name, value in fixed.items():
        lower[index[name]] = upper[index[name]] = value
    trajopt = KinematicTrajectoryOptimization(n, CONTROL_POINTS)
    prog = trajopt.get_mutable_prog()
    trajopt.AddDurationCost(1.0)
    trajopt.AddPathLengthCost(1.0)
    trajopt.AddPositionBounds(lower, upper)
    trajopt.AddVelocityBounds(plant.GetVelocityLowerLimits(), plant.GetVelocityUpperLimits())
    trajopt.AddDurationConstraint(0.5, 10.0)
    trajopt.AddPathPositionConstraint(start, start, 0)
    trajopt.AddPathPositionConstraint(goal, goal, 1)
    trajopt.AddPathVelocityConstraint(np.zeros(n), np.zeros(n), 0)
    trajopt.AddPathVelocityConstraint(np.zeros(n), np.zeros(n), 1)
    guess = np.linspace(start, goal, CONTROL_POINTS).T
    prog.SetInitialGuess(trajopt.control_points(), guess)
    result = Solve(prog)
    trajopt.SetInitialGuess(trajopt.ReconstructTrajectory(result))
    bound = query["min_distance"]
    constraint = MinimumDistanceLowerBoundConstraint(plant, bound, plant_context, None, bound + 0.01)
    for s in np.linspace(0, 1, COLLISION_SAMPLES)[1:-1]:
        trajopt.AddPathPositionConstraint(constraint, s)
    result = Solve(prog)
    seconds = time.perf_counter() - begin
    spline = trajopt.ReconstructTrajectory(result)
    times = np.linspace(spline.start_time(), spline.end_time(), SAMPLES)
    rows = [[float(spline.value(t)[index[name], 0]) for name in names] for t in times]
    rows[0], rows[-1] = list(query["start"]), list(query["goal"])
    return {"solved": bool(result.is_success()), "seconds": seconds, "path": rows,
            "solver": result.get_solver_id().name()}


def main() -> int:
    logging.getLogger("drake").setLevel(logging.ERROR)      # the URDF's unsupported tags, once per query
    return answer_queries(solve)


if __name__ == "__main__":
    sys.exit(main())
