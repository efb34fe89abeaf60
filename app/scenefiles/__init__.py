"""The scene on disk: presets, PNGs that carry their scene, user presets."""
