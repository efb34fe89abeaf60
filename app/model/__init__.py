"""The scene as data: scene, limits, materials, transforms, variants, floors."""
