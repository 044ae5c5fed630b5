"""Cost terms of eq. (15a), one file per task (pink-style)."""
