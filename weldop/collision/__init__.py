"""Collision geometry of the cell for python-fcl distance queries."""
