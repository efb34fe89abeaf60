"""The equation in float64: terms, light geometry, shading, ray casts, images."""
