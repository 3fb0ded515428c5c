"""Colours shared by the replay scenes (RGB 0-255)."""

GHOST_COLOR = (90, 160, 255)
"""The overlaid episode (a demonstration beside a policy's episode)."""
GHOST_OPACITY = 0.35
MAIN_TRAIL = (255, 140, 0)
"""The USV boat's travelled path."""
GHOST_TRAIL = GHOST_COLOR
