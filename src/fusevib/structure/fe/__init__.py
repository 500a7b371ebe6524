"""Finite elements (pyfe3d) for the aircraft: beam stick models, assembly, rigid links."""
