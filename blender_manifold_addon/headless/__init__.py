"""Building sculptures without Blender's window: the batch's work behind ``batch.py``."""
