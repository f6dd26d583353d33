"""Feature generators, one module per feature kind: its parameters, ports and node group.

Imported only from register(), so modules here may import bpy. Each generator module
defines its own ``classes`` tuple; add it to ``classes`` below to have it registered.
"""

classes = ()
