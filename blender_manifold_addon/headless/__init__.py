"""Building sculptures without Blender's window: the batch's work behind ``batch.py``, and the
sweep's behind ``sweep.py`` (many variants on a Dask cluster)."""
