"""Sensing: distributed PVDF patches on the wings, their voltages, and the deflection rebuilt from them."""
