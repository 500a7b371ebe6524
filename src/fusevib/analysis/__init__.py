"""Modal analysis and responses (modal superposition, state-space simulation, frequency response)."""
