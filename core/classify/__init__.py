"""The classifier: Balado et al. 2018, Sec. 3.1-3.3, and the steps beyond it.

:func:`classify_points` classifies local coordinates (the stages are listed at the top of
:mod:`.pipeline`); :func:`classify_file` reads a LAS/LAZ, classifies it and writes every
input point with its class and region (docs/method.md section 2). Each step of the
method is a module of this package.
"""
from .files import classify_cloud, classify_file
from .params import PARAM_DOCS, ClassifierParams, load_params
from .pipeline import STAGES, ClassificationResult, classify_points

__all__ = ["ClassifierParams", "load_params", "PARAM_DOCS", "ClassificationResult", "classify_points",
           "classify_cloud", "classify_file", "STAGES"]
