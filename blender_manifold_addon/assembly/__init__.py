"""From parts to one control mesh, without bpy: bands and tubes between ports, the
connecting sheet's anchors, symmetry copies, and the weld of it all."""
