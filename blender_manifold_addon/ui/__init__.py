"""The interface: the Manifold tab's panels and the add-on's preferences."""
