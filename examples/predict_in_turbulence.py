"""Fly the default aircraft through turbulence, fit a fuselage predictor, score it, stream it.

Run: python examples/predict_in_turbulence.py
"""

import numpy as np

import fusevib as fv

flight = fv.Flight(fv.default_aircraft(), airspeed_m_s=25.0, altitude_m=100.0)  # 60 patches
train = flight.fly(fv.Turbulence(), duration_s=120.0, dt=0.005, seed=1)  # moderate, Dryden
check = flight.fly(fv.Turbulence(), duration_s=60.0, dt=0.005, seed=2)
# Order 10: five modes below 25 Hz. stable=False keeps the pole at z = 1 that the charge
# amplifier's high-pass puts in the sensors -> fuselage dynamics (its inverse integrates).
estimator = fv.SubspaceID(order=10, feedthrough=True, noise_model=False, stable=False)
predictor = fv.FuselagePredictor(estimator=estimator)  # lead_samples=k: predict k samples ahead
predictor.fit(train.sensors, train.fuselage.select(["z", "rx", "ry"]))  # heave, roll, pitch
print("fit (%) on turbulence it never saw:", predictor.score_outputs(check.sensors, check.fuselage))
predictor.reset()  # on board: one sample of the 60 voltages in, one prediction out
stream = np.array([predictor.step(sample) for sample in check.sensors.values])
print("streamed = batch:", np.allclose(stream, predictor.predict(check.sensors), atol=1e-12))
