"""Whole-body QP controller of paper eq. (15): Pinocchio model terms, a pure QP builder, a ProxSuite adapter."""
