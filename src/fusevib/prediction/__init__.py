"""Prediction: fuselage motion from wing sensors, in batches or one sample at a time."""

from fusevib.prediction.predictor import FuselagePredictor, default_estimator

__all__ = ["FuselagePredictor", "default_estimator"]
