"""Scenarios: the aircraft, its loads, its sensors and the simulation, joined in one object."""

from fusevib.scenario.flight import DEFAULT_CHAIN, Flight
from fusevib.scenario.record import FlightRecord, read_flight

__all__ = ["DEFAULT_CHAIN", "Flight", "FlightRecord", "read_flight"]
