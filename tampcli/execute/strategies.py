"""When the executor replans: the strategies `tamp execute --strategy` names.

* open-loop: never; the plan runs to its end whatever the monitor sees.
* replan-on-failure: when a step failed (a grasp that did not take or was lost, a fall, the
  goal false at the end of the plan).
* replan-on-divergence: also when the world differs from the belief before anything failed
  (an object seen away from where it should be).
* resense: as replan-on-divergence, and before every pick a closer look at the object (with the
  look noise, by default a fraction of the pose noise).

Every strategy but open loop centres each grasp on where the object is best seen before the hand
goes down (executor.py): the mean of its sightings so far (fusion.py), and the closer look's for
resense. Only a look that no centred grasp can follow replaces the belief and replans. Every
strategy but open loop also guards the hand's way down to a grasp: a touch before the fingers
close stops it, backs it off, and is a failure of the pick (`touched`); so is a box the fingers
closed on with a pad over its edge, seen in the hand before they squeeze (`bad-grasp`).

A domain may declare its own look (looks.py): the planner then plans the looks, and each
strategy acts on what they see as on any divergence.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Strategy:
    name: str
    on_failure: bool        # replan when a step failed
    on_divergence: bool     # replan when the world differs, before a failure
    look: bool              # look again before each pick
    summary: str
    centre: bool = True     # centre each grasp on the object where it is best seen (fusion.py)
    guard: bool = True      # stop and back off when the hand touches an object on its way down to a grasp

    def replans(self, divergences) -> bool:
        return any(d.failure and self.on_failure or not d.failure and self.on_divergence for d in divergences)


STRATEGIES = {s.name: s for s in (
    Strategy("open-loop", False, False, False, "never replan", centre=False, guard=False),
    Strategy("replan-on-failure", True, False, False, "replan when a step failed"),
    Strategy("replan-on-divergence", True, True, False, "replan when the world differs from the belief"),
    Strategy("resense", True, True, True, "replan on divergence, and look again before each pick"),
)}
DEFAULT_STRATEGY = "replan-on-divergence"
