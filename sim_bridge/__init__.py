"""Simulator backends behind a small reset/step/close interface; PyBullet is the real one."""
