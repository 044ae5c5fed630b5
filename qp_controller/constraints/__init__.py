"""Constraints of eq. (15b)-(15h), one file per constraint family."""
