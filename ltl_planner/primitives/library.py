"""Every motion primitive built once per (start speed, start height, keyframe) and then only transformed."""

from ltl_planner.exceptions import PrimitiveError
from ltl_planner.primitives.primitive import MotionPrimitive


class PrimitiveLibrary:
    """Cache of MotionPrimitive keyed by (v0, z0, keyframe); primitives are invariant to the start pose."""

    def __init__(self, sample_period_s: float):
        self.sample_period_s = sample_period_s
        self._cache = {}

    def get(self, v0_mps: float, z0_m: float, keyframe):
        """The primitive, or None when its orbits do not cross (such keyframes give no successor)."""
        key = (v0_mps, z0_m, keyframe)
        if key not in self._cache:
            try:
                self._cache[key] = MotionPrimitive(v0_mps, z0_m, keyframe, self.sample_period_s)
            except PrimitiveError:
                self._cache[key] = None
        return self._cache[key]

    def __len__(self) -> int:
        return len(self._cache)
