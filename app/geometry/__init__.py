"""CPU geometry: meshes, primitives, mesh files, light placement."""
