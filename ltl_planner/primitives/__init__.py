"""Keyframe motion primitives of paper Sec. IV (eqs. 7-14)."""
