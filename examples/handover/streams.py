"""The handover example's stream code: tamp's pybullet/OMPL streams on the two-robot scene beside this file."""
from tampcli.geometry.streams import GeometricStreams

GEOMETRY = GeometricStreams.next_to(__file__)
STREAMS = GEOMETRY.streams()
values = GEOMETRY.values
from_json = GEOMETRY.from_json
