"""Prediction: fuselage motion from wing sensors, in batches or one sample at a time."""

from fusevib.prediction.predictor import FUSELAGE_DOFS, FuselagePredictor

__all__ = ["FUSELAGE_DOFS", "FuselagePredictor"]
