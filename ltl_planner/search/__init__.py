"""LTL-constrained A* over (automaton state, step state, CoM state) (paper Sec. V, Alg. 1)."""
