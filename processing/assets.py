"""Paths of the files the plugin ships beside its code, for the provider, the algorithms
and the desktop glue alike (a module of its own, so that none of them imports another
for a path)."""
import os

__all__ = ["ICON_PATH"]

#: the plugin's icon (toolbox, menu, toolbar)
ICON_PATH = os.path.join(os.path.dirname(os.path.dirname(__file__)), "icons", "urban_ground.svg")
