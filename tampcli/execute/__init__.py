"""Acting under uncertainty: `tamp execute` runs a robot plan in physics under noise models,
monitors every step and replans from what it sees (docs/execute.md).

noise.py: what goes wrong (pose noise, grasp noise, slips, disturbances); belief.py: what the
robot believes and the planning task it makes from it; monitor.py: what should hold against
what the simulator shows; strategies.py: when to replan; looks.py: a look the domain declares;
fusion.py: an object's estimate from its sightings; executor.py: the loop, one trial at a time
(it centres each grasp on that estimate and moves places clear of the others' uncertainty).
"""
