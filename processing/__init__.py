"""The Processing provider ``urbanground`` and one module per algorithm.

Algorithms only read parameters, call one core function, report progress and write
outputs; the work lives in :mod:`urban_ground.core`.
"""
