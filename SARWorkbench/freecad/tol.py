"""Tolerances of the workbench's own decisions, each with its reason."""

#: A mesh stands on the floor at the origin (``keys.floor_up``) when its lowest point is this
#: share of its largest extent from 0: 1 mm on a 1 m model. Asset stores' models stand exactly on
#: 0; a model that merely starts near it (a sofa's back 15 mm behind z = 0, 0.6 % of its width)
#: does not.
FLOOR_SHARE = 1e-3

#: A placement whose rotation is within this (per matrix entry) of the identity turns nothing:
#: float noise of a rotation by 0 degrees.
TURNED_NOTHING = 1e-9
